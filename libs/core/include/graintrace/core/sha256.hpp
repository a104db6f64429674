// SHA-256 content hashes (OpenSSL's EVP digest) for provenance and driver fingerprints.
#pragma once
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace graintrace {

/// Incremental SHA-256; `hex()` finishes the digest and returns 64 lowercase hex digits.
class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void update(const void* data, std::size_t size);
  void update(std::string_view text) { update(text.data(), text.size()); }
  [[nodiscard]] std::string hex();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// SHA-256 of a string, as hex.
[[nodiscard]] std::string sha256_hex(std::string_view text);
/// SHA-256 of a file's content, as hex; throws bad_input when the file cannot be read.
[[nodiscard]] std::string sha256_file(const std::filesystem::path& path);

}  // namespace graintrace
