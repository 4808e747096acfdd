"""The result file's per-run variables, generated from analysis/results/schema.hpp through
hmco._core.run_variables() by tests/python/test_python_run_schema.py (which checks it is current):
do not edit by hand. hmco.io reads files with it and needs no native module."""

NAN = float("nan")

# name: (dims, element kind, element bytes, _FillValue attribute or None)
RUN_VARIABLES = {
    'cell': (('run',), 'i', 4, None),
    'replicate': (('run',), 'i', 4, None),
    'status': (('run',), 'i', 1, None),
    'n_updates': (('run',), 'i', 4, None),
    'n_episodes': (('run',), 'i', 8, None),
    'n_steps': (('run',), 'i', 8, None),
    'n_skipped_loops': (('run',), 'i', 4, None),
    'theta_final': (('run', 'param'), 'f', 8, NAN),
    'theta': (('run', 'update', 'param'), 'f', 8, NAN),
    'grad': (('run', 'update', 'param'), 'f', 8, NAN),
    'return_mean': (('run', 'update'), 'f', 8, NAN),
    'n_loop_episodes': (('run', 'update'), 'i', 4, -1),
    'sigma': (('run', 'update', 'agent'), 'f', 8, NAN),
    'episode_return': (('run', 'episode'), 'f', 8, NAN),
}
# Present only with their dimension (episode) or feature (an adapting human); NaN when absent.
OPTIONAL_VARIABLES = ('episode_return',)
# HDF5 dataset names that differ from the NetCDF names (NetCDF-4 non-coordinate convention).
H5_NAMES = {'cell': '_nc4_non_coord_cell'}
# name: (long_name, units; '' = no units attribute)
ATTRIBUTES = {
    'cell': ('cell index of the run (cell-major: run = cell*replicates + replicate)', ''),
    'replicate': ('replicate index of the run within its cell', ''),
    'status': ('how the run ended (codes and names in flag_values, flag_meanings)', ''),
    'n_updates': ('policy updates applied', ''),
    'n_episodes': ('episodes simulated, skipped loops included', ''),
    'n_steps': ('environment steps simulated', ''),
    'n_skipped_loops': ('co-adaptation loops discarded without an update', ''),
    'theta_final': ('last finite policy parameters', 'engine units, see param_units(param); angles in rad'),
    'theta': ('policy parameters after the update (update 0 = initial policy)', 'engine units, see param_units(param); angles in rad'),
    'grad': ('gradient estimate that produced the update (update 0 = NaN)', 'return per engine unit of the parameter, see param_units(param); angles in rad'),
    'return_mean': ('mean return G of the loop that produced the update', ''),
    'n_loop_episodes': ('episodes in the loop that produced the update', ''),
    'sigma': ('exploration variance Sigma after the update (a variance, not a std)', ''),
    'episode_return': ('return G of every episode, in simulation order', ''),
}
# The built-in scenarios' declared outputs (engine/scenarios/run_output.hpp) that a schema-2 file
# held under another variable: kind: ((name, schema-2 name, per update, long_name, units), ...).
SCHEMA2_OUTPUTS = {
    'joystick': (
        ('human_x', 'human_kp', True, 'compensation x = x_f + x_s of the adapting human after the update (human.adapt, engine/MODEL.md 6.4; NaN for a fixed human)', 'rad'),
        ('human_x_final', 'human_kp_final', False, 'compensation x = x_f + x_s of the adapting human at the end of the run (NaN for a fixed human)', 'rad'),
    ),
    'seesaw': (
        ('zeta', 'zeta', True, "mean damping ratio of the applied gains over the loop's steps (engine/MODEL.md 6.2)", '1'),
        ('human_kp', 'human_kp', True, 'stiffness k_ph of the adapting human after the update (human.adapt, engine/MODEL.md 6.4; NaN for a fixed human)', 'N m/rad'),
        ('human_kp_final', 'human_kp_final', False, 'stiffness k_ph of the adapting human at the end of the run (NaN for a fixed human)', 'N m/rad'),
    ),
}
# The variables over `cell` that a precision study's file adds.
PRECISION_CELL_VARIABLES = ('cell_replicates', 'stop_reason', 'precision_estimate', 'precision_ci_half_width')
