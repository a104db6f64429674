// Hyperslab reads of row blocks (row_reader.hpp). Handles carry H5Dclose / H5Sclose as their
// closers, as libs/io does; no close is called by hand here.
#include "graintrace/io/row_reader.hpp"

#include "graintrace/core/error.hpp"

namespace graintrace::io {


RowReader::RowReader(const Group& group, const std::string& relative_path)
    : where_(group.file() + ": dataset " + group.child_path(relative_path)) {
  if (!group.is_dataset(relative_path)) throw bad_input(where_ + " is missing");
  if (group.dataset_dtype(relative_path) == Dtype::string) throw bad_input(where_ + ": holds strings, expected numbers");
  dims_ = group.dataset_shape(relative_path);
  if (dims_.empty()) throw bad_input(where_ + ": is a scalar, expected rows");
  rows_ = dims_[0];
  for (std::size_t k = 1; k < dims_.size(); ++k) row_size_ *= dims_[k];
  dataset_ = Handle(H5Dopen2(group.id(), relative_path.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset_.valid()) throw bad_input(where_ + ": cannot be opened");
}

void RowReader::read_raw(Dtype dtype, hsize_t first, hsize_t count, void* out) const {
  if (first + count > rows_) throw std::logic_error(where_ + ": row block past the end");
  if (count == 0) return;
  Handle file_space(H5Dget_space(dataset_.id()), H5Sclose);
  Shape start(dims_.size(), 0), block = dims_;
  start[0] = first;
  block[0] = count;
  Handle memory_space(H5Screate_simple(static_cast<int>(block.size()), block.data(), nullptr), H5Sclose);
  if (H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, start.data(), nullptr, block.data(), nullptr) < 0 ||
      H5Dread(dataset_.id(), native_type(dtype), memory_space.id(), file_space.id(), H5P_DEFAULT, out) < 0)
    throw bad_input(where_ + ": rows " + std::to_string(first) + ".." + std::to_string(first + count) +
                    " cannot be read (truncated file?)");
}

}  // namespace graintrace::io
