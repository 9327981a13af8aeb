#include "frontend/lzf.hpp"

#include <cstring>

#include <fmt/format.h>

#include "core/error.hpp"

namespace omnitraj {

void lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out,
                    std::size_t out_size, const std::string& file, const std::string& where) {
  std::size_t ip = 0, op = 0;  // positions in `in` and `out`
  while (ip < in_size) {
    const std::size_t run_at = ip;
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (len > in_size - ip)
        throw InputError(file, where,
                         fmt::format("the literal run at byte {} needs {} bytes, {} are left",
                                     run_at, len, in_size - ip));
      if (len > out_size - op)
        throw InputError(file, where,
                         fmt::format("the literal run at byte {} writes past the {} "
                                     "uncompressed bytes declared",
                                     run_at, out_size));
      std::memcpy(out + op, in + ip, len);
      ip += len, op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip == in_size)
        throw InputError(file, where,
                         fmt::format("the stream ends inside the back-reference at byte {}",
                                     run_at));
      len += in[ip++];
    }
    if (ip == in_size)
      throw InputError(file, where,
                       fmt::format("the stream ends inside the back-reference at byte {}",
                                   run_at));
    const std::size_t offset = ((ctrl & 31u) << 8) + in[ip++] + 1;
    len += 2;
    if (offset > op)
      throw InputError(file, where,
                       fmt::format("the back-reference at byte {} reaches {} bytes back, "
                                   "before the start of the output ({} bytes written)",
                                   run_at, offset, op));
    if (len > out_size - op)
      throw InputError(file, where,
                       fmt::format("the back-reference at byte {} writes past the {} "
                                   "uncompressed bytes declared",
                                   run_at, out_size));
    // Byte by byte: with offset < len the copy repeats what it has just written.
    for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - offset];
  }
  if (op != out_size)
    throw InputError(file, where,
                     fmt::format("decompresses to {} bytes, not the {} declared", op, out_size));
}

}  // namespace omnitraj
