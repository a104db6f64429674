#include "graintrace/report/staged_folder.hpp"

#include <algorithm>
#include <cerrno>
#include <fstream>

#include "graintrace/core/error.hpp"

namespace graintrace::report {

const std::filesystem::path& StagedFolder::stage(const std::string& relative) {
  auto it = outputs_.find(relative);
  if (it == outputs_.end()) {
    it = outputs_.emplace(relative, std::make_unique<io::AtomicOutput>(folder_ / relative)).first;
    order_.push_back(relative);
  }
  return it->second->temp_path();
}

void StagedFolder::write_text(const std::string& relative, const std::string& text) {
  const auto& path = stage(relative);
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.flush();
  if (!out) throw io_failure(path.string() + ": write failed (" + io::errno_text(errno) + ")");
}

void StagedFolder::discard(const std::string& relative) {
  outputs_.erase(relative);
  order_.erase(std::remove(order_.begin(), order_.end(), relative), order_.end());
}

void StagedFolder::commit(const std::string& last) {
  for (const auto& name : order_)
    if (name != last) outputs_.at(name)->commit();
  if (outputs_.count(last) != 0) outputs_.at(last)->commit();
  outputs_.clear();
  order_.clear();
}

}  // namespace graintrace::report
