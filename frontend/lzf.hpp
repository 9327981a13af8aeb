// LZF decompression (the compression of PCD's binary_compressed data), written from the
// format's description: a stream of runs, each opened by a control byte c:
//   c < 32:  a literal run, the next c + 1 bytes copied as they are;
//   c >= 32: a back-reference, len = c >> 5 (7: plus the next byte) and
//            offset = ((c & 31) << 8) + the next byte + 1; it copies len + 2 bytes from
//            `offset` bytes back in the output (the copy may overlap what it writes).
// Every read and write is bounds-checked, so a hostile stream ends in one InputError.
#pragma once

#include <cstddef>
#include <string>

namespace omnitraj {

// The most output one input byte can stand for (3 bytes make a back-reference of 264), so
// that a declared size no stream of `n` bytes can reach is refused before memory is taken.
inline constexpr std::size_t kLzfMaxExpansion = 88;

// Decompresses `in` into exactly `out_size` bytes at `out`. InputError(file, where, problem)
// when the stream ends inside a run, a back-reference reaches before the start of the output,
// the output would pass `out_size`, or the stream ends with fewer than `out_size` bytes.
void lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out,
                    std::size_t out_size, const std::string& file, const std::string& where);

}  // namespace omnitraj
