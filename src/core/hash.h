#pragma once
/// @file
/// FNV-1a, 64-bit: identifies inputs in manifests and hashes results in tests.

#include <cstdint>
#include <string>
#include <string_view>

namespace formica {

inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;

/// Continues an FNV-1a hash over the bytes.
constexpr std::uint64_t Fnv1a(std::string_view bytes, std::uint64_t h = kFnvOffset) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

/// Continues an FNV-1a hash over the bytes of a trivially copyable value.
template <typename T>
std::uint64_t Fnv1aValue(const T& v, std::uint64_t h = kFnvOffset) {
  return Fnv1a(std::string_view(reinterpret_cast<const char*>(&v), sizeof(T)), h);
}

/// A 64-bit value as 16 lowercase hex digits (how hashes appear in files).
inline std::string Hex64(std::uint64_t v) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) s[static_cast<std::size_t>(i)] = kDigits[v & 0xf];
  return s;
}

}  // namespace formica
