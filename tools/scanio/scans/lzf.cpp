// The stream is a sequence of runs, each opened by a control byte c:
//   c < 32           a literal run: the next c + 1 bytes are copied out;
//   c = LLLhhhhh     a back reference of L + 2 bytes (L < 7), or with L = 7
//                    of 9 + the next byte; then a byte l, and the bytes
//                    copied start (hhhhh << 8 | l) + 1 bytes back in the
//                    output, overlapping what they write when near.
#include "lzf.hpp"

namespace kestrel::scanio {

std::string lzf_decompress(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size) {
  size_t ip = 0, op = 0;
  auto at = [](size_t byte) { return " at byte " + std::to_string(byte) + " of the compressed data"; };
  while (ip < in_size) {
    const size_t run_at = ip;
    const unsigned c = in[ip++];
    if (c < 32) {
      const size_t len = c + 1;
      if (len > in_size - ip) return "a literal run of " + std::to_string(len) + " bytes is cut off" + at(run_at);
      if (len > out_size - op)
        return "a literal run of " + std::to_string(len) + " bytes goes past the " + std::to_string(out_size) +
               " unpacked bytes" + at(run_at);
      for (size_t k = 0; k < len; ++k) out[op++] = in[ip++];
      continue;
    }
    size_t len = c >> 5;
    if (len == 7) {
      if (ip >= in_size) return "a back reference is cut off" + at(run_at);
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) return "a back reference is cut off" + at(run_at);
    const size_t back = ((size_t(c) & 0x1f) << 8 | in[ip++]) + 1;
    if (back > op)
      return "a back reference reaches " + std::to_string(back) + " bytes back, before the start of the output (" +
             std::to_string(op) + " bytes so far)" + at(run_at);
    if (len > out_size - op)
      return "a back reference of " + std::to_string(len) + " bytes goes past the " + std::to_string(out_size) +
             " unpacked bytes" + at(run_at);
    // Byte by byte: a reference closer than its length repeats what it has just written.
    for (size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
  }
  if (op != out_size)
    return "it unpacks to " + std::to_string(op) + " bytes, not the " + std::to_string(out_size) + " declared";
  return "";
}

}  // namespace kestrel::scanio
