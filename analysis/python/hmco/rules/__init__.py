"""The verdict rules of the reproduction report, one module per topic, and the registry from a
claim's `rule.kind` (data/thesis_reference.toml) to the function that judges it.

A rule takes the loaded study files of its claim and the claim's [claim.rule] table (thresholds
live in the TOML, not here) and returns a Result: verdict, reason, table. Every statistic meets its
threshold by its 95% CI, never its point value (hmco.rules.base: the verdicts, `undecided` among them). The complexity rule is
separate (`rule_complexity(bench_dir, rule)`): it reads benchmark JSON, not study files.
"""
from .adapting_human import rule_adapting_human
from .base import NOT, PARTLY, PENDING, REPRODUCED, UNDECIDED, VERDICTS, Result, Verdict
from .complexity import fit_complexity, read_policy_update_benchmarks, rule_complexity
from .config import rule_config_match
from .convergence import rule_joystick_reach, rule_joystick_reward_compare
from .duo import rule_duo
from .hyperparameters import rule_hyperparameters
from .local_minima import rule_joystick_stuck, rule_twist_sweep
from .lm_lambda import rule_lm_lambda
from .lm_speedup import rule_lm_speedup
from .seesaw import rule_seesaw_gain_values
from .sensitivity import rule_seesaw_sensitivity
from .slacking import rule_slacking
from .twist_change import rule_twist_change

RULES = {
    "joystick_reach": rule_joystick_reach,
    "joystick_reward_compare": rule_joystick_reward_compare,
    "joystick_stuck": rule_joystick_stuck,
    "twist_sweep": rule_twist_sweep,
    "config_match": rule_config_match,
    "seesaw_gain_values": rule_seesaw_gain_values,
    "duo": rule_duo,
    "lm_speedup": rule_lm_speedup,
    "seesaw_sensitivity": rule_seesaw_sensitivity,
    "slacking": rule_slacking,  # beyond the thesis (data/beyond_reference.toml)
    "lm_lambda": rule_lm_lambda,
    "twist_change": rule_twist_change,
    "adapting_human": rule_adapting_human,
    "hyperparameters": rule_hyperparameters,  # designs (studies/beyond/hyperparameters*.toml)
}

__all__ = ["NOT", "PARTLY", "PENDING", "REPRODUCED", "RULES", "Result", "UNDECIDED", "VERDICTS", "Verdict", "fit_complexity",
           "read_policy_update_benchmarks", "rule_complexity"]
