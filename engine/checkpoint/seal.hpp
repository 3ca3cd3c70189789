// SPDX-License-Identifier: GPL-3.0-or-later
// The checkpoint's seal: a 512-byte HDF5 user block at the start of the file holding a magic
// line, the file's length and an XXH64 checksum of every byte after the block. The writer
// fills it in after the HDF5 file is closed (before the atomic rename); the reader checks it
// with plain file reads before HDF5 sees a byte, and then lets HDF5 parse the very bytes it
// checked (from memory), so that a damaged or edited file never reaches libhdf5's parser.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

// Bytes of the user block (an HDF5 user block is a power of two, at least 512).
inline constexpr std::size_t kSealBytes = 512;
// Its first line: the checkpoint format this build reads and writes.
inline constexpr const char* kSealMagic = "gouge checkpoint 2";

// XXH64 (Yann Collet's xxHash, 64-bit) of `n` bytes: fast and strong against accidental change
// (not a cryptographic hash: it protects against damage, not against a forger).
std::uint64_t xxh64(const void* data, std::size_t n, std::uint64_t seed = 0);

// The 512 bytes of the seal of a file of `length` bytes whose bytes after the block hash to
// `hash`: text lines, then zeros.
std::string seal_block(std::uint64_t length, std::uint64_t hash);

// Writes the seal of the file `path` (made with a user block of kSealBytes) for its current
// bytes. Throws std::runtime_error if it cannot. The writer calls it; tests and the fuzz target
// call it on a copy they edited, so that validation rather than the checksum meets the edit.
void seal_file(const std::string& path);

// The bytes of the checkpoint `path` once its seal is checked. Throws InputError naming the
// file and what is wrong: not a regular file (regular_file_problem), empty, not a checkpoint,
// an older format (no seal), a damaged seal, truncated, bytes appended, a checksum mismatch.
std::vector<unsigned char> read_sealed(const std::string& path);

// The same checks on bytes in memory (`path` only names them in messages).
void check_sealed(const std::string& path, const std::vector<unsigned char>& bytes);

}  // namespace gouge
