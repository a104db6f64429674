// Thin RAII over the HDF5 C API. Every hid_t lives in a Handle that closes it with the right
// function; no raw H5?close call exists outside src/h5.cpp. Files are opened read-only or
// created; datasets are written whole (small) or as chunked, compressed, extendible tables
// (large or growing: series, event journals). Every dataset written carries a `unit`.
#pragma once
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace graintrace::io {

/// Owns one HDF5 identifier and closes it with the matching function.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Handle(Handle&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& other) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }
  void reset();
  /// Gives up ownership without closing; returns the identifier.
  [[nodiscard]] hid_t release() {
    const hid_t id = id_;
    id_ = H5I_INVALID_HID;
    return id;
  }
  [[nodiscard]] hid_t id() const { return id_; }
  [[nodiscard]] bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  Closer closer_ = nullptr;
};

/// Element types the project stores.
enum class Dtype { float64, int64, int32, uint8, string };
[[nodiscard]] const char* dtype_name(Dtype dtype);

template <typename T> struct DtypeOf;
template <> struct DtypeOf<double> { static constexpr Dtype value = Dtype::float64; };
template <> struct DtypeOf<std::int64_t> { static constexpr Dtype value = Dtype::int64; };
template <> struct DtypeOf<std::int32_t> { static constexpr Dtype value = Dtype::int32; };
template <> struct DtypeOf<std::uint8_t> { static constexpr Dtype value = Dtype::uint8; };

using Shape = std::vector<hsize_t>;

/// The native (in-memory) HDF5 type of a numeric element type.
[[nodiscard]] hid_t native_type(Dtype dtype);

/// A group (or the file's root group) of an open file; `file` names the file in errors.
class Group {
 public:
  Group(Handle handle, std::string file, std::string path)
      : handle_(std::move(handle)), file_(std::move(file)), path_(std::move(path)) {}
  [[nodiscard]] hid_t id() const { return handle_.id(); }
  [[nodiscard]] const std::string& file() const { return file_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Absolute path of a child ("/particles/all" + "position").
  [[nodiscard]] std::string child_path(const std::string& name) const;

  [[nodiscard]] bool has(const std::string& relative_path) const;
  [[nodiscard]] Group open_group(const std::string& relative_path) const;
  [[nodiscard]] Group create_group(const std::string& name) const;
  [[nodiscard]] bool has_attribute(const std::string& name) const;

  void set_attribute(const std::string& name, const std::string& value) const;
  void set_attribute(const std::string& name, const char* value) const { set_attribute(name, std::string(value)); }
  void set_attribute(const std::string& name, double value) const;
  void set_attribute(const std::string& name, std::int64_t value) const;
  void set_attribute(const std::string& name, const std::vector<double>& value) const;
  void set_attribute(const std::string& name, const std::vector<std::int64_t>& value) const;
  void set_attribute(const std::string& name, const std::vector<std::string>& value) const;
  [[nodiscard]] std::string string_attribute(const std::string& name) const;
  [[nodiscard]] double real_attribute(const std::string& name) const;
  [[nodiscard]] std::int64_t integer_attribute(const std::string& name) const;
  [[nodiscard]] std::vector<double> real_list_attribute(const std::string& name) const;

  /// Writes a whole dataset of `shape` (row-major) with a `unit` attribute; chunked and
  /// compressed when it holds more than a few thousand elements.
  template <typename T>
  void write(const std::string& name, const std::vector<T>& data, const Shape& shape, const std::string& unit) const {
    write_raw(name, DtypeOf<T>::value, data.data(), shape, unit);
  }
  /// Writes a 1-D dataset of strings.
  void write_strings(const std::string& name, const std::vector<std::string>& data, const std::string& unit) const;
  /// Reads a whole dataset as T (converting numeric types); `shape` receives its shape.
  template <typename T>
  [[nodiscard]] std::vector<T> read(const std::string& relative_path, Shape* shape = nullptr) const {
    std::vector<T> data;
    read_raw(relative_path, DtypeOf<T>::value, data, shape);
    return data;
  }
  [[nodiscard]] std::vector<std::string> read_strings(const std::string& relative_path) const;
  /// Shape and stored element type of a dataset.
  [[nodiscard]] Shape dataset_shape(const std::string& relative_path) const;
  [[nodiscard]] Dtype dataset_dtype(const std::string& relative_path) const;
  /// `unit` attribute of a dataset ("" when absent).
  [[nodiscard]] std::string dataset_unit(const std::string& relative_path) const;
  /// Names of the direct children (groups and datasets), sorted.
  [[nodiscard]] std::vector<std::string> children() const;
  [[nodiscard]] bool is_dataset(const std::string& relative_path) const;

 private:
  void write_raw(const std::string& name, Dtype dtype, const void* data, const Shape& shape, const std::string& unit) const;
  template <typename T>
  void read_raw(const std::string& relative_path, Dtype dtype, std::vector<T>& data, Shape* shape) const;
  [[nodiscard]] Handle open_dataset(const std::string& relative_path) const;

  Handle handle_;
  std::string file_;
  std::string path_;
};

/// An open HDF5 file. Reading opens read-only; `create` truncates (use AtomicOutput's temp path).
class File {
 public:
  [[nodiscard]] static File open_read(const std::filesystem::path& path);
  [[nodiscard]] static File create(const std::filesystem::path& path);
  [[nodiscard]] Group root() const;
  [[nodiscard]] const std::string& name() const { return name_; }
  File(File&&) noexcept = default;
  File& operator=(File&&) noexcept = default;
  ~File();
  /// Flushes and closes; a NaN or infinity the schema does not allow becomes numerical_failure
  /// (nothing of the file is kept), a write the system refused io_failure with its reason.
  void close();
  /// Closes without reporting errors, with every object still open in the file (after a failure).
  void discard();

 private:
  File(Handle handle, std::string name) : handle_(std::move(handle)), name_(std::move(name)) {}
  Handle handle_;
  std::string name_;
  bool writable_ = false;
};

/// Throws numerical_failure naming the dataset and element when a float dataset of `file`
/// holds NaN or infinity that its schema (the file's stamp) does not allow (schema.cpp).
void require_finite(const File& file);

/// A 2-D dataset of `columns` columns that grows by appending rows (chunked, compressed).
class Table {
 public:
  Table(const Group& parent, const std::string& name, Dtype dtype, hsize_t columns, const std::string& unit,
        hsize_t chunk_rows = 4096);
  /// Appends `rows` rows from row-major `data` (rows × columns elements).
  template <typename T>
  void append(const T* data, hsize_t rows) {
    append_raw(DtypeOf<T>::value, data, rows);
  }
  [[nodiscard]] hsize_t rows() const { return rows_; }

 private:
  void append_raw(Dtype dtype, const void* data, hsize_t rows);
  Handle dataset_;
  std::string where_;
  Dtype dtype_;
  hsize_t columns_;
  hsize_t rows_ = 0;
};

/// Turns off HDF5's own error printing (we report errors ourselves). Called by File.
void silence_hdf5_errors();

}  // namespace graintrace::io
