#pragma once
// LZF decompression (the raw stream of liblzf, as binary_compressed PCD
// stores it: no chunk headers). Every read and write is bounds-checked: a
// corrupt stream is an error, never a read or write outside the buffers.
#include <cstddef>
#include <cstdint>
#include <string>

namespace kestrel::scanio {

/// The most LZF can expand: a 3-byte back reference stands for at most 264 bytes.
constexpr uint64_t kMaxLzfRatio = 88;

/// Unpacks `in` into exactly `out_size` bytes at `out`. Returns "" on
/// success, else what is wrong and at which byte of `in`.
std::string lzf_decompress(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size);

}  // namespace kestrel::scanio
