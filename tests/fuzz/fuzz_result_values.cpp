// Structured libFuzzer target over the result reader's schema and value checks and over
// `hmco summarize` (analysis/summary/summarize.hpp): the fuzzer input picks well-formed but hostile
// edits, applied through the HDF5 C API to a copy of a valid result file (fuzz_result_common.hpp:
// HMCO_FUZZ_RESULT_FILES), and optionally changes of HDF5's own metadata bytes after them; the copy
// is then re-stamped (stamp_file_checksum), so the checksum gate passes and the reader's own checks
// — and, with byte changes, libhdf5's parser — are what stands between the edit and the numbers.
// Then read_results (checksum on) and summarize + format_table + format_csv run on it: in this
// process when HDF5 wrote every byte of the structure (its own output), in a reader process
// (fuzz_result_common.hpp read_untrusted, as the product does) when metadata bytes were changed.
// Allowed: success or results::FormatError. Any other exception, a crash of this process, a
// sanitizer report in it, or an HDF5 object left open by the in-process reader is a bug.
//
// Input: byte 0 picks the base file, then up to kMaxOps edits, each an op byte and its arguments
// (all read sequentially; past the end of the input every byte is 0):
//   0 overwrite elements of a dataset      [pick][how][per element: index u32, kind, raw u64]
//   1 replace a dataset (shape and/or type) [pick][mode][type][rank][dims...][data...]
//   2 delete a root attribute               [pick]
//   3 retype a root attribute               [pick][type][space][data...]
//   4 replace a root string attribute       [target][flags][length u16][text]  (config_toml mostly)
//   5 delete / rewrite a dataset attribute  [pick][attr][flags][length u16][text]
//   6 resize a chunked dataset              [pick][dims...]
//   7 swap two datasets or hard-link one over another [pick][pick][flags]
//   8 something that is not the file's own dataset [pick][kind]: an external link to another base
//     file's dataset, a soft link, a group, data in an external file, a virtual dataset, a filter
//     hmco does not write (scale-offset) — each refused by the reader
//   9 change a byte of HDF5's metadata after the edits [region u16][offset u16][how][value]
//     (fuzz_result_common.hpp edit_metadata: the global heap of the strings, object headers,
//     B-trees, fractal heaps, the superblock, their checksums recomputed)
// A dataset `pick` < 128 names a schema variable (kTargets), otherwise any root link.
// Built by tests/fuzz/CMakeLists.txt (asan preset, -fsanitize=fuzzer).
#include <hdf5.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/summary/summarize.hpp"
#include "tests/fuzz/fuzz_result_common.hpp"

namespace {

constexpr const char* kName = "fuzz_result_values";
constexpr int kMaxOps = 12;
constexpr hsize_t kMaxElements = 4096;

using hmco::fuzz::Input;

// Datasets a schema-aware edit aims at: the per-run variables, the dimensions, the label variables.
const char* const kTargets[] = {
    "status", "_nc4_non_coord_cell", "replicate", "n_updates", "n_episodes", "n_steps", "n_skipped_loops",
    "theta_final", "theta", "grad", "return_mean", "n_loop_episodes", "sigma", "zeta", "episode_return",
    "run", "update", "param", "cell", "agent", "episode", "param_name", "param_units", "agent_name",
};
constexpr std::size_t kNumTargets = sizeof kTargets / sizeof kTargets[0];

// Owns one HDF5 identifier of any kind.
class Id {
 public:
  explicit Id(hid_t id = -1) : id_(id) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(o.id_) { o.id_ = -1; }
  Id& operator=(Id&& o) noexcept {
    std::swap(id_, o.id_);
    return *this;
  }
  ~Id() {
    if (id_ >= 0) H5Idec_ref(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
};

std::vector<std::string> root_links(hid_t file) {
  std::vector<std::string> out;
  H5G_info_t info{};
  if (H5Gget_info(file, &info) < 0) return out;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256] = {};
    if (H5Lget_name_by_idx(file, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) > 0)
      out.emplace_back(name);
  }
  return out;
}

std::vector<std::string> attribute_names(hid_t object) {
  std::vector<std::string> out;
  for (hsize_t i = 0; i < 256; ++i) {
    char name[256] = {};
    if (H5Aget_name_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT) < 0) break;
    out.emplace_back(name);
  }
  return out;
}

std::string pick_dataset(hid_t file, Input& in) {
  const std::uint8_t pick = in.u8();
  if (pick < 128) return kTargets[pick % kNumTargets];
  const std::vector<std::string> links = root_links(file);
  return links.empty() ? std::string(kTargets[0]) : links[pick % links.size()];
}

bool exists(hid_t file, const std::string& name) { return H5Lexists(file, name.c_str(), H5P_DEFAULT) > 0; }

// Whether the harness may write data into `ds`: not a virtual dataset, whose selected writes
// libhdf5 1.10 itself crashes on (H5S_select_project_intersection) — the reader refuses such a
// dataset whatever its values, so nothing is lost by leaving its data alone.
bool own_storage(hid_t ds) {
  Id dcpl(H5Dget_create_plist(ds));
  return dcpl.ok() && H5Pget_layout(dcpl.get()) != H5D_VIRTUAL;
}

Id vlen_string_type() {
  Id t(H5Tcopy(H5T_C_S1));
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

// A file type for a replacement dataset or attribute; `fixed_size` for the fixed-length string.
Id make_type(std::uint8_t pick, std::uint8_t fixed_size) {
  switch (pick % 13) {
    case 0: return Id(H5Tcopy(H5T_STD_I8LE));
    case 1: return Id(H5Tcopy(H5T_STD_I32LE));
    case 2: return Id(H5Tcopy(H5T_STD_I64LE));
    case 3: return Id(H5Tcopy(H5T_STD_U64LE));
    case 4: return Id(H5Tcopy(H5T_IEEE_F32LE));
    case 5: return Id(H5Tcopy(H5T_IEEE_F64LE));
    case 6: return vlen_string_type();
    case 7: {
      Id t(H5Tcopy(H5T_C_S1));
      H5Tset_size(t.get(), static_cast<std::size_t>(fixed_size % 16) + 1);
      return t;
    }
    case 8: {
      Id t(H5Tcreate(H5T_COMPOUND, 12));
      H5Tinsert(t.get(), "a", 0, H5T_IEEE_F64LE);
      H5Tinsert(t.get(), "b", 8, H5T_STD_I32LE);
      return t;
    }
    case 9: {
      const hsize_t two = 2;
      return Id(H5Tarray_create2(H5T_IEEE_F64LE, 1, &two));
    }
    case 10: return Id(H5Tcreate(H5T_OPAQUE, 4));
    case 11: return Id(H5Tcopy(H5T_STD_B8LE));
    default: return Id(H5Tcopy(H5T_STD_U8LE));
  }
}

// Writes `n` elements of file type `type` through `mem_space`/`file_space` from the input's bytes.
herr_t write_from_input(hid_t object, bool attribute, hid_t type, hid_t mem_space, hid_t file_space, hsize_t n,
                        Input& in) {
  if (H5Tis_variable_str(type) > 0) {
    std::vector<std::string> texts(n);
    std::vector<const char*> pointers(n);
    for (hsize_t i = 0; i < n; ++i) {
      texts[i] = in.bytes(in.u8() % 40);
      pointers[i] = texts[i].c_str();
    }
    return attribute ? H5Awrite(object, type, pointers.data())
                     : H5Dwrite(object, type, mem_space, file_space, H5P_DEFAULT, pointers.data());
  }
  const std::size_t size = H5Tget_size(type);
  std::string raw = in.bytes(static_cast<std::size_t>(n) * size);
  raw.resize(static_cast<std::size_t>(n) * size, '\0');
  return attribute ? H5Awrite(object, type, raw.data())
                   : H5Dwrite(object, type, mem_space, file_space, H5P_DEFAULT, raw.data());
}

double hostile_double(Input& in) {
  const std::uint8_t kind = in.u8();
  const std::uint64_t raw = in.u64();
  switch (kind % 14) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return -std::numeric_limits<double>::quiet_NaN();
    case 2: return std::numeric_limits<double>::signaling_NaN();
    case 3: return std::numeric_limits<double>::infinity();
    case 4: return -std::numeric_limits<double>::infinity();
    case 5: return DBL_MAX;
    case 6: return -DBL_MAX;
    case 7: return std::numeric_limits<double>::denorm_min();
    case 8: return -0.0;
    case 9: return 1e300;
    case 10: return static_cast<double>(static_cast<std::int8_t>(raw));
    case 11: return static_cast<double>(static_cast<std::int64_t>(raw));
    case 12: return static_cast<double>(static_cast<std::int8_t>(raw)) * 1e-3;
    default: {
      double d;
      std::memcpy(&d, &raw, sizeof d);
      return d;
    }
  }
}

std::int64_t hostile_integer(Input& in) {
  const std::uint8_t kind = in.u8();
  const std::uint64_t raw = in.u64();
  switch (kind % 12) {
    case 0: return -1;
    case 1: return static_cast<std::int8_t>(raw);  // small, incl. the status codes and near-dimension values
    case 2: return static_cast<std::int64_t>(raw);
    case 3: return std::numeric_limits<std::int64_t>::min();
    case 4: return std::numeric_limits<std::int64_t>::max();
    case 5: return std::numeric_limits<std::int32_t>::min();
    case 6: return std::numeric_limits<std::int32_t>::max();
    case 7: return std::int64_t{1} << 31;
    case 8: return (std::int64_t{1} << 32) + 1;
    case 9: return -static_cast<std::int64_t>(raw % 1000);
    case 10: return static_cast<std::int64_t>(raw % 1000);
    default: return static_cast<std::int64_t>(raw % 16) - 4;
  }
}

// Flat index → coordinates of a row-major `dims` shape.
std::vector<hsize_t> unravel(hsize_t flat, const std::vector<hsize_t>& dims) {
  std::vector<hsize_t> c(dims.size());
  for (std::size_t i = dims.size(); i-- > 0;) {
    c[i] = dims[i] ? flat % dims[i] : 0;
    flat = dims[i] ? flat / dims[i] : 0;
  }
  return c;
}

// 0: overwrite one to four elements, or all of them, with hostile values.
void overwrite_elements(hid_t file, Input& in) {
  const std::string name = pick_dataset(file, in);
  const std::uint8_t how = in.u8();
  if (!exists(file, name)) return;
  Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  if (!ds.ok() || !own_storage(ds.get())) return;
  Id space(H5Dget_space(ds.get()));
  Id type(H5Dget_type(ds.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  const hssize_t points = H5Sget_simple_extent_npoints(space.get());
  if (rank < 0 || points <= 0 || static_cast<hsize_t>(points) > kMaxElements) return;
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  const H5T_class_t cls = H5Tget_class(type.get());
  const bool all = how & 0x80;
  const hsize_t n = all ? static_cast<hsize_t>(points) : hsize_t{how % 4u} + 1;
  std::vector<hsize_t> coords;
  for (hsize_t i = 0; i < n && !all; ++i) {
    const std::vector<hsize_t> c = unravel(in.u32() % static_cast<hsize_t>(points), dims);
    coords.insert(coords.end(), c.begin(), c.end());
  }
  if (!all && rank > 0 && H5Sselect_elements(space.get(), H5S_SELECT_SET, n, coords.data()) < 0) return;
  Id mem(H5Screate_simple(1, &n, nullptr));
  if (cls == H5T_FLOAT) {
    const double one = hostile_double(in);
    std::vector<double> v(n, one);
    if (!all)
      for (hsize_t i = 1; i < n; ++i) v[i] = hostile_double(in);
    H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, mem.get(), space.get(), H5P_DEFAULT, v.data());
  } else if (cls == H5T_INTEGER) {
    const std::int64_t one = hostile_integer(in);
    std::vector<std::int64_t> v(n, one);
    if (!all)
      for (hsize_t i = 1; i < n; ++i) v[i] = hostile_integer(in);
    H5Dwrite(ds.get(), H5T_NATIVE_INT64, mem.get(), space.get(), H5P_DEFAULT, v.data());
  } else {
    write_from_input(ds.get(), false, type.get(), mem.get(), space.get(), n, in);
  }
}

// Reads a string attribute of `object` ("" and false when absent or not a string).
bool get_string_attribute(hid_t object, const char* name, std::string* out) {
  if (H5Aexists(object, name) <= 0) return false;
  Id a(H5Aopen(object, name, H5P_DEFAULT));
  Id t(H5Aget_type(a.get()));
  if (!a.ok() || H5Tget_class(t.get()) != H5T_STRING) return false;
  Id space(H5Aget_space(a.get()));
  if (H5Sget_simple_extent_npoints(space.get()) != 1) return false;
  if (H5Tis_variable_str(t.get()) > 0) {
    char* s = nullptr;
    if (H5Aread(a.get(), t.get(), &s) < 0 || !s) return false;
    *out = s;
    H5free_memory(s);
    return true;
  }
  std::string buf(H5Tget_size(t.get()), '\0');
  if (H5Aread(a.get(), t.get(), buf.data()) < 0) return false;
  *out = buf.c_str();
  return true;
}

// Replaces (or creates) attribute `name` of `object` by a scalar string: variable-length UTF-8 like
// the writer's, or fixed-length (then the text may hold NUL bytes).
void put_string_attribute(hid_t object, const std::string& name, const std::string& text, bool fixed) {
  if (H5Aexists(object, name.c_str()) > 0) H5Adelete(object, name.c_str());
  Id space(H5Screate(H5S_SCALAR));
  if (fixed) {
    Id t(H5Tcopy(H5T_C_S1));
    H5Tset_size(t.get(), std::max<std::size_t>(1, text.size()));
    H5Tset_cset(t.get(), H5T_CSET_UTF8);
    Id a(H5Acreate2(object, name.c_str(), t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    std::string buf = text;
    buf.resize(std::max<std::size_t>(1, text.size()), '\0');
    if (a.ok()) H5Awrite(a.get(), t.get(), buf.data());
  } else {
    Id t = vlen_string_type();
    Id a(H5Acreate2(object, name.c_str(), t.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
    const char* p = text.c_str();
    if (a.ok()) H5Awrite(a.get(), t.get(), &p);
  }
}

// 1: replace a dataset by one of another shape and/or element type, keeping its config_key attribute.
void replace_dataset(hid_t file, Input& in) {
  const std::string name = pick_dataset(file, in);
  const std::uint8_t mode = in.u8() % 4;
  const std::uint8_t type_pick = in.u8();
  const std::uint8_t rank_pick = in.u8();
  std::vector<hsize_t> old_dims;
  Id old_type;
  std::string config_key;
  bool had_key = false;
  if (exists(file, name)) {
    Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
    if (ds.ok()) {
      Id space(H5Dget_space(ds.get()));
      const int rank = H5Sget_simple_extent_ndims(space.get());
      if (rank > 0) {
        old_dims.resize(static_cast<std::size_t>(rank));
        H5Sget_simple_extent_dims(space.get(), old_dims.data(), nullptr);
      }
      old_type = Id(H5Dget_type(ds.get()));
      had_key = get_string_attribute(ds.get(), "config_key", &config_key);
    }
    if (H5Ldelete(file, name.c_str(), H5P_DEFAULT) < 0) return;
  }
  // mode 0: same shape, new type; 1: new shape, same type; 2: both new; 3: scalar or null dataspace.
  Id type = (mode == 1 && old_type.ok()) ? Id(H5Tcopy(old_type.get())) : make_type(type_pick, rank_pick);
  Id space;
  hsize_t n = 0;
  if (mode == 3) {
    space = Id(H5Screate(rank_pick & 1 ? H5S_NULL : H5S_SCALAR));
    n = rank_pick & 1 ? 0 : 1;
  } else {
    std::vector<hsize_t> dims = old_dims;
    if (mode != 0) {
      dims.assign(rank_pick % 4, 0);
      for (std::size_t i = 0; i < dims.size(); ++i) {
        const std::uint8_t d = in.u8();
        if ((d & 0x80) && i < old_dims.size())
          dims[i] = static_cast<hsize_t>(std::max<std::int64_t>(0, static_cast<std::int64_t>(old_dims[i]) + (d & 3) - 1));
        else
          dims[i] = d % 7;
      }
    }
    n = 1;
    for (hsize_t d : dims) n *= d;
    if (n > kMaxElements) return;
    space = dims.empty() ? Id(H5Screate(H5S_SCALAR)) : Id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr));
  }
  Id ds(H5Dcreate2(file, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!ds.ok()) return;
  if (had_key) put_string_attribute(ds.get(), "config_key", config_key, false);
  if (n > 0) write_from_input(ds.get(), false, type.get(), H5S_ALL, H5S_ALL, n, in);
}

std::string pick_root_attribute(hid_t file, std::uint8_t pick) {
  const std::vector<std::string> names = attribute_names(file);
  return names.empty() ? std::string() : names[pick % names.size()];
}

// 2: delete a root attribute.
void delete_root_attribute(hid_t file, Input& in) {
  const std::string name = pick_root_attribute(file, in.u8());
  if (!name.empty()) H5Adelete(file, name.c_str());
}

// 3: a root attribute of another type or shape.
void retype_root_attribute(hid_t file, Input& in) {
  const std::string name = pick_root_attribute(file, in.u8());
  const std::uint8_t type_pick = in.u8(), space_pick = in.u8();
  if (name.empty()) return;
  H5Adelete(file, name.c_str());
  Id type = make_type(type_pick, space_pick);
  const hsize_t k = space_pick % 4;
  Id space(space_pick & 0x80   ? H5Screate(H5S_NULL)
           : space_pick & 0x40 ? H5Screate_simple(1, &k, nullptr)
                               : H5Screate(H5S_SCALAR));
  Id a(H5Acreate2(file, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT));
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (a.ok() && n > 0) write_from_input(a.get(), true, type.get(), H5S_ALL, H5S_ALL, static_cast<hsize_t>(n), in);
}

// 4: a root string attribute (mostly config_toml, the summarize input) replaced by fuzzer text.
void replace_root_text(hid_t file, Input& in) {
  const std::uint8_t target = in.u8(), flags = in.u8();
  const std::string text = in.bytes(in.u16() % 8192);
  const std::string name = target < 160 ? "config_toml" : target < 200 ? "sweep_axes" : pick_root_attribute(file, target);
  if (!name.empty()) put_string_attribute(file, name, text, flags & 1);
}

// 5: delete or rewrite an attribute of a dataset (config_key of a sweep axis, NAME of a dimension, ...).
void edit_dataset_attribute(hid_t file, Input& in) {
  const std::string name = pick_dataset(file, in);
  const std::uint8_t pick = in.u8(), flags = in.u8();
  const std::string text = in.bytes(in.u16() % 1024);
  if (!exists(file, name)) return;
  Id ds(H5Oopen(file, name.c_str(), H5P_DEFAULT));
  if (!ds.ok()) return;
  const std::vector<std::string> names = attribute_names(ds.get());
  const std::string attr = (pick & 0x80) || names.empty() ? std::string("config_key") : names[pick % names.size()];
  if (flags & 1) H5Adelete(ds.get(), attr.c_str());
  else put_string_attribute(ds.get(), attr, text, flags & 2);
}

// 6: change the extent of a chunked dataset (within its maximum dimensions).
void resize_dataset(hid_t file, Input& in) {
  const std::string name = pick_dataset(file, in);
  if (!exists(file, name)) return;
  Id ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  if (!ds.ok() || !own_storage(ds.get())) return;
  Id space(H5Dget_space(ds.get()));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank <= 0) return;
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), max(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), dims.data(), max.data());
  hsize_t n = 1;
  for (int i = 0; i < rank; ++i) {
    const hsize_t limit = max[i] == H5S_UNLIMITED ? dims[i] + 3 : max[i];
    dims[i] = in.u8() % (limit + 1);
    n *= dims[i];
  }
  if (n <= kMaxElements) H5Dset_extent(ds.get(), dims.data());
}

// 7: swap two root objects' names, or hard-link the first over the second.
void swap_or_alias(hid_t file, Input& in) {
  const std::string a = pick_dataset(file, in), b = pick_dataset(file, in);
  const std::uint8_t flags = in.u8();
  if (a == b || !exists(file, a)) return;
  if (flags & 1) {
    if (exists(file, b)) H5Ldelete(file, b.c_str(), H5P_DEFAULT);
    H5Lcreate_hard(file, a.c_str(), file, b.c_str(), H5P_DEFAULT, H5P_DEFAULT);
    return;
  }
  if (!exists(file, b)) return;
  H5Lmove(file, a.c_str(), file, "__fuzz_swap", H5P_DEFAULT, H5P_DEFAULT);
  H5Lmove(file, b.c_str(), file, a.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  H5Lmove(file, "__fuzz_swap", file, b.c_str(), H5P_DEFAULT, H5P_DEFAULT);
}

// 8: an object that is not the file's own dataset, replacing a pick or beside it.
void foreign_object(hid_t file, Input& in) {
  const std::string name = pick_dataset(file, in);
  const std::uint8_t kind = in.u8();
  // Links and mappings lead to a scratch copy of another base, never to a base: later edits write
  // through them (an external link opens its target with this file's read-write intent), and the
  // bases are shared by every fuzzer that runs at the same time.
  const auto& bases = hmco::fuzz::base_files(kName);
  const hmco::fuzz::BaseFile& other_base = bases[kind % bases.size()];
  const std::string other = hmco::fuzz::scratch_path(kName) + ".foreign.h5";
  hmco::fuzz::write_bytes(other, other_base.bytes.data(), other_base.bytes.size());
  const std::string target = (kind & 0x80) && exists(file, name) ? name : std::string("__fuzz_extra");
  if (exists(file, target)) H5Ldelete(file, target.c_str(), H5P_DEFAULT);
  const hsize_t n = 4;
  Id space(H5Screate_simple(1, &n, nullptr));
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE));
  switch (kind % 6) {
    case 0:
      H5Lcreate_external(other.c_str(), ("/" + name).c_str(), file, target.c_str(), H5P_DEFAULT, H5P_DEFAULT);
      return;
    case 1: H5Lcreate_soft(("/" + name).c_str(), file, target.c_str(), H5P_DEFAULT, H5P_DEFAULT); return;
    case 2: {
      Id group(H5Gcreate2(file, target.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
      return;
    }
    case 3: {  // never a base file: HDF5 would write into it
      const std::string raw = hmco::fuzz::scratch_path(kName) + ".raw";
      const std::uint8_t zeros[n * 8] = {};
      hmco::fuzz::write_bytes(raw, zeros, sizeof zeros);
      H5Pset_external(dcpl.get(), raw.c_str(), 0, n * 8);
      break;
    }
    case 4: H5Pset_virtual(dcpl.get(), space.get(), other.c_str(), ("/" + name).c_str(), space.get()); break;
    default:
      H5Pset_chunk(dcpl.get(), 1, &n);
      H5Pset_scaleoffset(dcpl.get(), H5Z_SO_FLOAT_DSCALE, 2);
  }
  Id ds(H5Dcreate2(file, target.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  if (ds.ok() && kind % 6 == 5) {
    const double zeros[4] = {};
    H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, zeros);
  }
}

// One op 9: applied to the bytes after the file is closed.
struct MetadataEdit {
  std::uint16_t region = 0, offset = 0;
  std::uint8_t how = 0, value = 0;
};

// Applies the HDF5-API edits; returns the metadata byte changes to make once the file is closed.
std::vector<MetadataEdit> apply_edits(const std::string& path, Input& in) {
  std::vector<MetadataEdit> later;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) hmco::fuzz::fail(kName, "cannot open the copy of a valid base file: " + path);
  for (int op = 0; op < kMaxOps && !in.empty(); ++op) {
    switch (in.u8() % 10) {
      case 0: overwrite_elements(file, in); break;
      case 1: replace_dataset(file, in); break;
      case 2: delete_root_attribute(file, in); break;
      case 3: retype_root_attribute(file, in); break;
      case 4: replace_root_text(file, in); break;
      case 5: edit_dataset_attribute(file, in); break;
      case 6: resize_dataset(file, in); break;
      case 7: swap_or_alias(file, in); break;
      case 8: foreign_object(file, in); break;
      default: {
        MetadataEdit e;
        e.region = in.u16();
        e.offset = in.u16();
        e.how = in.u8();
        e.value = in.u8();
        later.push_back(e);
      }
    }
  }
  const ssize_t left = H5Fget_obj_count(file, H5F_OBJ_ALL) - 1;
  if (left != 0) hmco::fuzz::fail(kName, "the harness left " + std::to_string(left) + " HDF5 objects open");
  if (H5Fclose(file) < 0) hmco::fuzz::fail(kName, "H5Fclose of the edited copy failed");
  return later;
}

// The metadata changes of op 9, on the structures of the edited file.
void edit_bytes(const std::string& path, const std::vector<MetadataEdit>& edits) {
  std::vector<std::uint8_t> b = hmco::fuzz::read_bytes(path);
  const std::vector<hmco::testing::MetadataRegion> regions = hmco::testing::metadata_regions(b);
  for (const MetadataEdit& e : edits) hmco::fuzz::edit_metadata(b, regions, e.region, e.offset, e.how, e.value);
  hmco::fuzz::write_bytes(path, b.data(), b.size());
}

void summarize_it(const hmco::results::ResultFile& f) {
  const std::vector<hmco::summary::CellSummary> cells = hmco::summary::summarize(f);
  (void)hmco::summary::format_table(cells, {}, f.study_name);
  (void)hmco::summary::format_csv(cells);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the harness' own failed edits are expected; keep stderr clean
  (void)hmco::fuzz::base_files(kName);
  return 0;
}

namespace {

// The open HDF5 objects by type and name (what a leak report should say).
std::string open_object_names() {
  const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (n <= 0) return "";
  std::vector<hid_t> ids(static_cast<std::size_t>(n));
  const ssize_t got = H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_ALL, ids.size(), ids.data());
  std::string out;
  for (ssize_t i = 0; i < got; ++i) {
    char name[256] = "?";
    H5Iget_name(ids[static_cast<std::size_t>(i)], name, sizeof name);
    const H5I_type_t type = H5Iget_type(ids[static_cast<std::size_t>(i)]);
    out += std::string(i ? ", " : "") + (type == H5I_FILE ? "file " : type == H5I_DATASET ? "dataset " :
                                         type == H5I_GROUP ? "group " : type == H5I_ATTR ? "attribute " :
                                         type == H5I_DATATYPE ? "datatype " : "object ") + name;
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& bases = hmco::fuzz::base_files(kName);
  Input in(data, size);
  const hmco::fuzz::BaseFile& base = bases[in.u8() % bases.size()];
  const std::string& path = hmco::fuzz::scratch_path(kName);
  hmco::fuzz::write_bytes(path, base.bytes.data(), base.bytes.size());
  const std::vector<MetadataEdit> bytes_later = apply_edits(path, in);
  if (!bytes_later.empty()) edit_bytes(path, bytes_later);
  try {
    hmco::results::stamp_file_checksum(path);
  } catch (const std::exception& e) {
    hmco::fuzz::fail(kName, std::string("stamp_file_checksum failed on an HDF5-edited copy: ") + e.what());
  }
  try {
    if (!bytes_later.empty()) {  // libhdf5 may crash on these: read as the product does, in a reader process
      hmco::fuzz::read_untrusted(path, summarize_it);
    } else {
      hmco::results::ReadOptions options;
      options.verify_checksum = true;
      summarize_it(hmco::results::read_results(path, options));
    }
  } catch (const hmco::results::FormatError&) {
    // the expected answer to a hostile file
  } catch (const std::exception& e) {
    hmco::fuzz::fail(kName, std::string("unexpected exception (not FormatError): ") + e.what());
  }
  const ssize_t open = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  if (open != 0) hmco::fuzz::fail(kName, "read_results/summarize left " + std::to_string(open) + " HDF5 objects open: " +
                                             open_object_names());
  return 0;
}
