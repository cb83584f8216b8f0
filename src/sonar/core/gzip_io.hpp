#pragma once

#include <string>

namespace sonar::core {

/// Gzip-compresses bytes deterministically (no file name, mtime 0): the same input always
/// gives the same output. `level` is zlib's 1 (fastest) .. 9 (smallest).
std::string gzipCompress(const std::string& data, int level = 6);

/// Decompresses a gzip stream; throws InputError naming `source` when the data is not gzip or
/// is truncated or corrupt.
std::string gzipDecompress(const std::string& data, const std::string& source);

/// Reads a whole file's bytes. Throws InputError naming the file when it cannot be opened.
std::string readFileBytes(const std::string& path);

/// Reads a whole file; a name ending in ".gz" is decompressed. Throws InputError.
std::string readMaybeGzipFile(const std::string& path);

}  // namespace sonar::core
