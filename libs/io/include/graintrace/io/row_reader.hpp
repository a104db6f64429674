// Reading a numeric dataset a block of rows at a time (HDF5 hyperslabs), so an arbitrarily
// long journal is streamed through fixed memory. Rows are along the first dimension; the
// other dimensions are read whole.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "graintrace/io/h5.hpp"

namespace graintrace::io {

/// An open numeric dataset read by rows.
class RowReader {
 public:
  /// Opens `relative_path` under `group`; bad_input naming file and dataset when absent.
  RowReader(const Group& group, const std::string& relative_path);
  /// Rows (first dimension).
  [[nodiscard]] hsize_t rows() const { return rows_; }
  /// Elements per row (product of the other dimensions; 1 for a 1-D dataset).
  [[nodiscard]] hsize_t row_size() const { return row_size_; }
  /// Reads rows [first, first + count) into `out` (count × row_size elements, row-major),
  /// converting to T.
  template <typename T>
  void read(hsize_t first, hsize_t count, std::vector<T>& out) const {
    out.resize(static_cast<std::size_t>(count * row_size_));
    read_raw(DtypeOf<T>::value, first, count, out.data());
  }
  /// "file: dataset /path" for messages.
  [[nodiscard]] const std::string& where() const { return where_; }

 private:
  void read_raw(Dtype dtype, hsize_t first, hsize_t count, void* out) const;
  Handle dataset_;
  Shape dims_;
  hsize_t rows_ = 0;
  hsize_t row_size_ = 1;
  std::string where_;
};

}  // namespace graintrace::io
