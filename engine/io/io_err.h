// Internal to engine/io: the one error formatter of the C++ island (image and glTF), so every
// "path: why" message is written into the caller's buffer the same way.
#ifndef NACRE_IO_ERR_H
#define NACRE_IO_ERR_H

#include <cstddef>

namespace nacre_io {

// printf into err (errlen bytes, always terminated); nothing when err is null or errlen 0.
__attribute__((format(printf, 3, 4))) void set_err(char *err, size_t errlen, const char *fmt, ...);

// The input-file cap (nacre/util.h): false with "the file is N MiB; the cap ... (raise it with
// ...)" in why when `bytes` is over it.
bool within_file_cap(unsigned long long bytes, char *why, size_t whylen);

} // namespace nacre_io

using nacre_io::set_err;

#endif
