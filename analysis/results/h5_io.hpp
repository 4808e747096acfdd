#pragma once
// Typed helpers over the HDF5 C API used by the writer and the reader: attributes (numeric scalars
// and vectors, UTF-8 strings), chunked datasets, hyperslab writes, whole-dataset reads, and
// variable-length string datasets. Every helper throws (h5_handle.hpp) with `where` in the message.
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/results/h5_handle.hpp"
#include "analysis/results/schema.hpp"
#include "engine/study.hpp"

namespace hmco::results {

template <class T> hid_t native_type();
template <> inline hid_t native_type<std::int8_t>() { return H5T_NATIVE_INT8; }
template <> inline hid_t native_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> inline hid_t native_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t native_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> inline hid_t native_type<double>() { return H5T_NATIVE_DOUBLE; }
// Status is an int8 enum: stored and read as its code (range-checked after reading).
template <> inline hid_t native_type<hmco::Status>() { return H5T_NATIVE_INT8; }

H5Handle utf8_string_type(const std::string& where);  // variable-length, UTF-8

// ---- attributes (an existing attribute of the same name is replaced) ----
bool has_attribute(hid_t object, const std::string& name, const std::string& where);
void write_attribute_raw(hid_t object, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                         const void* data, const std::string& where);
template <class T>
void write_attribute(hid_t object, const std::string& name, T value, const std::string& where) {
  write_attribute_raw(object, name, native_type<T>(), {}, &value, where);
}
template <class T>
void write_attribute(hid_t object, const std::string& name, const std::vector<T>& values, const std::string& where) {
  write_attribute_raw(object, name, native_type<T>(), {values.size()}, values.data(), where);
}
void write_string_attribute(hid_t object, const std::string& name, const std::string& value,
                            const std::string& where);

// Scalar (or single-element) numeric attribute, converted by HDF5 to T.
template <class T>
T read_attribute(hid_t object, const std::string& name, const std::string& where);
std::string read_string_attribute(hid_t object, const std::string& name, const std::string& where);
// The type class (H5T_INTEGER, H5T_FLOAT, H5T_STRING, ...) and number of values of an attribute.
struct AttributeKind {
  H5T_class_t type_class;
  std::int64_t values;
};
AttributeKind attribute_kind(hid_t object, const std::string& name, const std::string& where);
// Every value of an integer attribute (any integer type, any shape), as int64; throws for another class.
std::vector<std::int64_t> read_integer_attribute(hid_t object, const std::string& name, const std::string& where);

// ---- datasets ----
// A dataset of fixed shape `dims` and file type `type`; chunked + shuffle + deflate when `chunk` is
// non-empty; fill value `fill` given in memory type `fill_type` (null = HDF5 default). Object timestamps are off so two
// identical studies give identical objects.
H5Handle create_dataset(hid_t file, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                        const std::vector<hsize_t>& chunk, const void* fill, hid_t fill_type,
                        const std::string& where);
H5Handle open_dataset(hid_t file, const std::string& name, const std::string& where);
bool has_link(hid_t file, const std::string& name, const std::string& where);
std::vector<hsize_t> dataset_shape(hid_t dataset, const std::string& where);

// Write the block [start, start + count) from a dense row-major buffer of `memory_type`.
void write_hyperslab(hid_t dataset, hid_t memory_type, const std::vector<hsize_t>& start,
                     const std::vector<hsize_t>& count, const void* data, const std::string& where);
// Reads the whole dataset into `data`, a buffer of `elements` values of `memory_type`; throws if the
// dataset does not hold exactly that many.
void read_all(hid_t dataset, hid_t memory_type, void* data, std::size_t elements, const std::string& where);
// True if the dataset's stored type is the schema element type (class, size and sign).
bool element_type_is(hid_t dataset, Element element, const std::string& where);
// Read the block [start, start + count) into a dense row-major buffer of `memory_type`.
void read_hyperslab(hid_t dataset, hid_t memory_type, const std::vector<hsize_t>& start,
                    const std::vector<hsize_t>& count, void* data, const std::string& where);

void write_strings(hid_t dataset, const std::vector<std::string>& values, const std::string& where);
std::vector<std::string> read_strings(hid_t dataset, const std::string& where);

}  // namespace hmco::results
