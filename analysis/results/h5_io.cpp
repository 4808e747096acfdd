#include "analysis/results/h5_io.hpp"

#include <stdexcept>

#include "analysis/results/schema.hpp"

namespace hmco::results {

H5Handle utf8_string_type(const std::string& where) {
  H5Handle type(check_id(H5Tcopy(H5T_C_S1), where, "H5Tcopy(string type)"));
  check(H5Tset_size(type.get(), H5T_VARIABLE), where, "H5Tset_size(variable)");
  check(H5Tset_cset(type.get(), H5T_CSET_UTF8), where, "H5Tset_cset(UTF-8)");
  return type;
}

bool has_attribute(hid_t object, const std::string& name, const std::string& where) {
  const htri_t exists = H5Aexists(object, name.c_str());
  if (exists < 0) throw_hdf5_failure(where, "H5Aexists('" + name + "')");
  return exists > 0;
}

void write_attribute_raw(hid_t object, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                         const void* data, const std::string& where) {
  const std::string op = "attribute '" + name + "'";
  if (has_attribute(object, name, where)) check(H5Adelete(object, name.c_str()), where, "H5Adelete " + op);
  H5Handle space(check_id(dims.empty() ? H5Screate(H5S_SCALAR)
                                       : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                          where, "dataspace of " + op));
  H5Handle a(check_id(H5Acreate2(object, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), where,
                      "H5Acreate " + op));
  check(H5Awrite(a.get(), type, data), where, "H5Awrite " + op);
}

void write_string_attribute(hid_t object, const std::string& name, const std::string& value,
                            const std::string& where) {
  const H5Handle type = utf8_string_type(where);
  const char* text = value.c_str();
  write_attribute_raw(object, name, type.get(), {}, &text, where);
}

static H5Handle open_attribute(hid_t object, const std::string& name, const std::string& where) {
  if (!has_attribute(object, name, where)) throw std::runtime_error(where + ": attribute '" + name + "' missing");
  return H5Handle(check_id(H5Aopen(object, name.c_str(), H5P_DEFAULT), where, "H5Aopen '" + name + "'"));
}

static hssize_t attribute_points(hid_t a, const std::string& where, const std::string& name) {
  H5Handle space(check_id(H5Aget_space(a), where, "H5Aget_space '" + name + "'"));
  return H5Sget_simple_extent_npoints(space.get());
}

template <class T>
T read_attribute(hid_t object, const std::string& name, const std::string& where) {
  const H5Handle a = open_attribute(object, name, where);
  H5Handle type(check_id(H5Aget_type(a.get()), where, "H5Aget_type '" + name + "'"));
  const H5T_class_t cls = H5Tget_class(type.get());
  if ((cls != H5T_INTEGER && cls != H5T_FLOAT) || attribute_points(a.get(), where, name) != 1)
    throw std::runtime_error(where + ": attribute '" + name + "' is not a numeric scalar");
  T value{};
  check(H5Aread(a.get(), native_type<T>(), &value), where, "H5Aread '" + name + "'");
  return value;
}
template std::int32_t read_attribute<std::int32_t>(hid_t, const std::string&, const std::string&);
template std::int64_t read_attribute<std::int64_t>(hid_t, const std::string&, const std::string&);
template std::uint64_t read_attribute<std::uint64_t>(hid_t, const std::string&, const std::string&);
template double read_attribute<double>(hid_t, const std::string&, const std::string&);

AttributeKind attribute_kind(hid_t object, const std::string& name, const std::string& where) {
  const H5Handle a = open_attribute(object, name, where);
  H5Handle type(check_id(H5Aget_type(a.get()), where, "H5Aget_type '" + name + "'"));
  return {H5Tget_class(type.get()), static_cast<std::int64_t>(attribute_points(a.get(), where, name))};
}

std::vector<std::int64_t> read_integer_attribute(hid_t object, const std::string& name, const std::string& where) {
  const H5Handle a = open_attribute(object, name, where);
  H5Handle type(check_id(H5Aget_type(a.get()), where, "H5Aget_type '" + name + "'"));
  const hssize_t points = attribute_points(a.get(), where, name);
  if (H5Tget_class(type.get()) != H5T_INTEGER || points < 0)
    throw std::runtime_error(where + ": attribute '" + name + "' is not integers");
  std::vector<std::int64_t> values(static_cast<std::size_t>(points));
  if (points > 0) check(H5Aread(a.get(), H5T_NATIVE_INT64, values.data()), where, "H5Aread '" + name + "'");
  return values;
}

std::string read_string_attribute(hid_t object, const std::string& name, const std::string& where) {
  const H5Handle a = open_attribute(object, name, where);
  H5Handle type(check_id(H5Aget_type(a.get()), where, "H5Aget_type '" + name + "'"));
  if (H5Tget_class(type.get()) != H5T_STRING || attribute_points(a.get(), where, name) != 1)
    throw std::runtime_error(where + ": attribute '" + name + "' is not a single string");
  const htri_t variable = H5Tis_variable_str(type.get());
  if (variable < 0) throw_hdf5_failure(where, "H5Tis_variable_str '" + name + "'");
  if (variable > 0) {
    const H5Handle memory = utf8_string_type(where);
    char* text = nullptr;
    check(H5Aread(a.get(), memory.get(), &text), where, "H5Aread '" + name + "'");
    std::string value = text != nullptr ? text : "";
    H5free_memory(text);
    return value;
  }
  const std::size_t size = H5Tget_size(type.get());
  std::string value(size, '\0');
  check(H5Aread(a.get(), type.get(), value.data()), where, "H5Aread '" + name + "'");
  value.resize(value.find('\0') == std::string::npos ? size : value.find('\0'));
  return value;
}

H5Handle create_dataset(hid_t file, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                        const std::vector<hsize_t>& chunk, const void* fill, hid_t fill_type,
                        const std::string& where) {
  const std::string op = "dataset '" + name + "'";
  H5Handle space(check_id(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), where,
                          "dataspace of " + op));
  H5Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), where, "H5Pcreate(dcpl) for " + op));
  check(H5Pset_obj_track_times(dcpl.get(), false), where, "H5Pset_obj_track_times for " + op);
  if (!chunk.empty()) {
    check(H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data()), where, "H5Pset_chunk for " + op);
    check(H5Pset_shuffle(dcpl.get()), where, "H5Pset_shuffle for " + op);
    check(H5Pset_deflate(dcpl.get(), kDeflateLevel), where, "H5Pset_deflate for " + op);
    check(H5Pset_fletcher32(dcpl.get()), where, "H5Pset_fletcher32 for " + op);
  }
  if (fill != nullptr) check(H5Pset_fill_value(dcpl.get(), fill_type, fill), where, "H5Pset_fill_value for " + op);
  return H5Handle(check_id(H5Dcreate2(file, name.c_str(), type, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                           where, "H5Dcreate " + op));
}

H5Handle open_dataset(hid_t file, const std::string& name, const std::string& where) {
  return H5Handle(check_id(H5Dopen2(file, name.c_str(), H5P_DEFAULT), where, "H5Dopen '" + name + "'"));
}

bool has_link(hid_t file, const std::string& name, const std::string& where) {
  const htri_t exists = H5Lexists(file, name.c_str(), H5P_DEFAULT);
  if (exists < 0) throw_hdf5_failure(where, "H5Lexists('" + name + "')");
  return exists > 0;
}

std::vector<hsize_t> dataset_shape(hid_t dataset, const std::string& where) {
  H5Handle space(check_id(H5Dget_space(dataset), where, "H5Dget_space"));
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) throw_hdf5_failure(where, "H5Sget_simple_extent_ndims");
  if (rank > H5S_MAX_RANK) throw std::runtime_error(where + ": dataspace of rank " + std::to_string(rank));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr), where, "H5Sget_simple_extent_dims");
  return dims;
}

void write_hyperslab(hid_t dataset, hid_t memory_type, const std::vector<hsize_t>& start,
                     const std::vector<hsize_t>& count, const void* data, const std::string& where) {
  H5Handle file_space(check_id(H5Dget_space(dataset), where, "H5Dget_space"));
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), where,
        "H5Sselect_hyperslab");
  H5Handle memory_space(check_id(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), where,
                                 "memory dataspace"));
  check(H5Dwrite(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), where, "H5Dwrite");
}

void read_hyperslab(hid_t dataset, hid_t memory_type, const std::vector<hsize_t>& start,
                    const std::vector<hsize_t>& count, void* data, const std::string& where) {
  H5Handle file_space(check_id(H5Dget_space(dataset), where, "H5Dget_space"));
  check(H5Sselect_hyperslab(file_space.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), where,
        "H5Sselect_hyperslab");
  H5Handle memory_space(check_id(H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr), where,
                                 "memory dataspace"));
  check(H5Dread(dataset, memory_type, memory_space.get(), file_space.get(), H5P_DEFAULT, data), where, "H5Dread");
}

void read_all(hid_t dataset, hid_t memory_type, void* data, std::size_t elements, const std::string& where) {
  // The memory space is the buffer's, never the file's: a file whose shape differs (or changed since
  // it was measured) is an error, not a write past the buffer.
  const std::vector<hsize_t> shape = dataset_shape(dataset, where);
  std::size_t n = 1;
  for (hsize_t d : shape) n *= static_cast<std::size_t>(d);
  if (n != elements)
    throw std::runtime_error(where + ": holds " + std::to_string(n) + " values, expected " + std::to_string(elements));
  if (elements == 0) return;
  const hsize_t count = elements;
  H5Handle memory_space(check_id(H5Screate_simple(1, &count, nullptr), where, "memory dataspace"));
  check(H5Dread(dataset, memory_type, memory_space.get(), H5S_ALL, H5P_DEFAULT, data), where, "H5Dread");
}

bool element_type_is(hid_t dataset, Element element, const std::string& where) {
  H5Handle type(check_id(H5Dget_type(dataset), where, "H5Dget_type"));
  const H5T_class_t cls = H5Tget_class(type.get());
  const std::size_t size = H5Tget_size(type.get());
  switch (element) {
    case Element::kInt8: return cls == H5T_INTEGER && size == 1 && H5Tget_sign(type.get()) == H5T_SGN_2;
    case Element::kInt32: return cls == H5T_INTEGER && size == 4 && H5Tget_sign(type.get()) == H5T_SGN_2;
    case Element::kInt64: return cls == H5T_INTEGER && size == 8 && H5Tget_sign(type.get()) == H5T_SGN_2;
    case Element::kFloat64: return cls == H5T_FLOAT && size == 8;
  }
  return false;
}

void write_strings(hid_t dataset, const std::vector<std::string>& values, const std::string& where) {
  const H5Handle type = utf8_string_type(where);
  std::vector<const char*> pointers;
  pointers.reserve(values.size());
  for (const std::string& v : values) pointers.push_back(v.c_str());
  check(H5Dwrite(dataset, type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()), where, "H5Dwrite(strings)");
}

std::vector<std::string> read_strings(hid_t dataset, const std::string& where) {
  const std::vector<hsize_t> shape = dataset_shape(dataset, where);
  if (shape.size() != 1) throw std::runtime_error(where + ": expected a 1-D string variable");
  H5Handle file_type(check_id(H5Dget_type(dataset), where, "H5Dget_type"));
  if (H5Tget_class(file_type.get()) != H5T_STRING || H5Tis_variable_str(file_type.get()) <= 0)
    throw std::runtime_error(where + ": expected variable-length strings");
  if (shape[0] > (hsize_t{1} << 32)) throw std::runtime_error(where + ": implausibly many strings");
  const H5Handle type = utf8_string_type(where);
  std::vector<char*> pointers(shape[0], nullptr);
  const hsize_t count = shape[0];
  if (count == 0) return {};
  H5Handle memory_space(check_id(H5Screate_simple(1, &count, nullptr), where, "memory dataspace"));
  check(H5Dread(dataset, type.get(), memory_space.get(), H5S_ALL, H5P_DEFAULT, pointers.data()), where, "H5Dread(strings)");
  std::vector<std::string> values;
  values.reserve(pointers.size());
  for (char* p : pointers) {
    values.emplace_back(p != nullptr ? p : "");
    H5free_memory(p);
  }
  return values;
}

}  // namespace hmco::results
