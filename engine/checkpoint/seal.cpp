// SPDX-License-Identifier: GPL-3.0-or-later
// The checkpoint seal: XXH64 written from its specification
// (github.com/Cyan4973/xxHash/blob/dev/doc/xxhash_spec.md), the user block and its checks.
#include "engine/checkpoint/seal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "engine/errors.hpp"
#include "engine/input_file.hpp"

namespace gouge {

namespace {

constexpr std::uint64_t kP1 = 0x9E3779B185EBCA87ull, kP2 = 0xC2B2AE3D27D4EB4Full,
                        kP3 = 0x165667B19E3779F9ull, kP4 = 0x85EBCA77C2B2AE63ull,
                        kP5 = 0x27D4EB2F165667C5ull;

constexpr std::uint64_t rotl(std::uint64_t x, int r) { return (x << r) | (x >> (64 - r)); }
// Little-endian reads (the engine runs on little-endian machines; memcpy keeps it aligned-safe).
std::uint64_t read64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
std::uint64_t read32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
std::uint64_t round64(std::uint64_t acc, std::uint64_t in) {
  return rotl(acc + in * kP2, 31) * kP1;
}
std::uint64_t merge64(std::uint64_t acc, std::uint64_t v) {
  return (acc ^ round64(0, v)) * kP1 + kP4;
}

const unsigned char kHdf5Signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw InputError("checkpoint " + quote_cut(path) + " " + what);
}

}  // namespace

std::uint64_t xxh64(const void* data, std::size_t n, std::uint64_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  const unsigned char* const end = p + n;
  std::uint64_t h;
  if (n >= 32) {
    std::uint64_t v1 = seed + kP1 + kP2, v2 = seed + kP2, v3 = seed, v4 = seed - kP1;
    for (; end - p >= 32; p += 32) {
      v1 = round64(v1, read64(p));
      v2 = round64(v2, read64(p + 8));
      v3 = round64(v3, read64(p + 16));
      v4 = round64(v4, read64(p + 24));
    }
    h = rotl(v1, 1) + rotl(v2, 7) + rotl(v3, 12) + rotl(v4, 18);
    h = merge64(merge64(merge64(merge64(h, v1), v2), v3), v4);
  } else {
    h = seed + kP5;
  }
  h += static_cast<std::uint64_t>(n);
  for (; end - p >= 8; p += 8) h = rotl(h ^ round64(0, read64(p)), 27) * kP1 + kP4;
  if (end - p >= 4) {
    h = rotl(h ^ (read32(p) * kP1), 23) * kP2 + kP3;
    p += 4;
  }
  for (; p < end; ++p) h = rotl(h ^ (*p * kP5), 11) * kP1;
  h ^= h >> 33;
  h *= kP2;
  h ^= h >> 29;
  h *= kP3;
  h ^= h >> 32;
  return h;
}

std::string seal_block(std::uint64_t length, std::uint64_t hash) {
  char text[kSealBytes];
  const int n = std::snprintf(text, sizeof text,
                              "%s\nbytes %" PRIu64 "\nxxh64 %016" PRIx64
                              "\n(the checksum covers every byte after these %zu; gouge checks "
                              "it before it reads the HDF5 file that follows)\n",
                              kSealMagic, length, hash, kSealBytes);
  std::string block(kSealBytes, '\0');
  std::memcpy(block.data(), text, static_cast<std::size_t>(n));
  return block;
}

void seal_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR);
  if (fd < 0) throw std::runtime_error("checkpoint '" + path + "': cannot open it to seal it");
  struct stat st {};
  std::vector<unsigned char> bytes;
  bool ok = ::fstat(fd, &st) == 0 && static_cast<std::size_t>(st.st_size) >= kSealBytes;
  if (ok) {
    bytes.resize(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    while (ok && got < bytes.size()) {
      const ssize_t r = ::pread(fd, bytes.data() + got, bytes.size() - got, static_cast<off_t>(got));
      ok = r > 0;
      if (ok) got += static_cast<std::size_t>(r);
    }
  }
  if (ok) {
    const std::string block =
        seal_block(bytes.size(), xxh64(bytes.data() + kSealBytes, bytes.size() - kSealBytes));
    ok = ::pwrite(fd, block.data(), block.size(), 0) == static_cast<ssize_t>(block.size());
  }
  ::close(fd);
  if (!ok) throw std::runtime_error("checkpoint '" + path + "': writing its checksum failed");
}

namespace {

// The checks of the seal that need only the file's first bytes (`head`, up to kSealBytes of
// them) and its size `n`; returns the checksum the seal states.
std::uint64_t check_head(const std::string& path, const unsigned char* head, std::size_t got,
                         std::size_t n) {
  if (n == 0) refuse(path, "is empty (0 bytes): not a gouge checkpoint");
  const std::size_t magic = std::strlen(kSealMagic);
  if (got >= sizeof kHdf5Signature && std::memcmp(head, kHdf5Signature, 8) == 0)
    refuse(path, "is an HDF5 file without the checksummed header a gouge checkpoint starts "
                 "with: a checkpoint of an older gouge (format 1; the checkpoint format changed "
                 "and this build reads only '" + std::string(kSealMagic) +
                 "'), or another HDF5 file such as a results file. Start the run again, or "
                 "resume it with the gouge that wrote the checkpoint");
  const char* prefix = "gouge checkpoint ";
  if (got < std::strlen(prefix) || std::memcmp(head, prefix, std::strlen(prefix)) != 0)
    refuse(path, "is not a gouge checkpoint (it does not start with '" + std::string(kSealMagic) +
                     "' and is not an HDF5 file)");
  if (got < magic + 1 || std::memcmp(head, kSealMagic, magic) != 0 || head[magic] != '\n') {
    std::string line;
    for (std::size_t i = 0; i < std::min<std::size_t>(got, 60) && head[i] != '\n'; ++i)
      line += static_cast<char>(head[i]);
    refuse(path, "has the header line '" + cut(line, 60) + "', this build reads '" +
                     std::string(kSealMagic) + "': another checkpoint format, or a damaged header");
  }
  if (n < kSealBytes)
    refuse(path, "is truncated: " + std::to_string(n) + " bytes, less than its " +
                     std::to_string(kSealBytes) + "-byte header");
  // The header must be exactly what the writer renders for the length and checksum it states,
  // so that a changed byte anywhere in it (its padding too) is found.
  std::uint64_t length = 0, hash = 0;
  const std::string text(reinterpret_cast<const char*>(head), kSealBytes);
  const std::string fmt = std::string(kSealMagic) + "\nbytes %" SCNu64 "\nxxh64 %16" SCNx64;
  if (text.find('\0') == std::string::npos ||
      std::sscanf(text.c_str(), fmt.c_str(), &length, &hash) != 2 ||
      std::memcmp(seal_block(length, hash).data(), head, kSealBytes) != 0)
    refuse(path, "has a damaged header (its first " + std::to_string(kSealBytes) +
                     " bytes, which hold its length and checksum): the file was changed or "
                     "damaged after it was written");
  if (n < length)
    refuse(path, "is truncated: " + std::to_string(n) + " bytes of the " + std::to_string(length) +
                     " it was written with");
  if (n > length)
    refuse(path, "has " + std::to_string(n - length) + " bytes more than the " +
                     std::to_string(length) + " it was written with (appended to since)");
  return hash;
}

void check_hash(const std::string& path, const std::vector<unsigned char>& bytes,
                std::uint64_t hash) {
  char want[24], got[24];
  std::snprintf(want, sizeof want, "%016" PRIx64, hash);
  std::snprintf(got, sizeof got, "%016" PRIx64,
                xxh64(bytes.data() + kSealBytes, bytes.size() - kSealBytes));
  if (std::strcmp(want, got) != 0)
    refuse(path, "is corrupt: its checksum (xxh64 " + std::string(got) + ") is not the " +
                     std::string(want) + " it was written with; the file was changed or damaged "
                     "after it was written. Resume from the previous checkpoint (.prev) if there "
                     "is one");
}

}  // namespace

void check_sealed(const std::string& path, const std::vector<unsigned char>& bytes) {
  const std::uint64_t hash =
      check_head(path, bytes.data(), std::min(bytes.size(), kSealBytes), bytes.size());
  check_hash(path, bytes, hash);
}

std::vector<unsigned char> read_sealed(const std::string& path) {
  if (const auto problem = regular_file_problem(path)) refuse(path, *problem);
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) refuse(path, "cannot be opened for reading");
  // The seal first: a file that is not a checkpoint (a results file of gigabytes given by
  // mistake) is refused from its first bytes and its size, unread.
  struct stat st {};
  std::vector<unsigned char> bytes;
  bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
  const auto read_to = [&](std::size_t want) {
    std::size_t got = bytes.size();
    bytes.resize(want);
    while (ok && got < want) {
      const ssize_t r = ::read(fd, bytes.data() + got, want - got);
      if (r == 0) break;  // shorter than when it was looked at: the checks below say so
      ok = r > 0;
      if (ok) got += static_cast<std::size_t>(r);
    }
    bytes.resize(got);
  };
  std::uint64_t hash = 0;
  if (ok) {
    const auto size = static_cast<std::size_t>(st.st_size);
    read_to(std::min(size, kSealBytes));
    if (ok) {
      try {
        hash = check_head(path, bytes.data(), bytes.size(), size);
      } catch (...) {
        ::close(fd);
        throw;
      }
      read_to(size);
    }
  }
  ::close(fd);
  if (!ok) refuse(path, "cannot be read");
  // Read again as it is now (it may have changed since the size was taken).
  check_head(path, bytes.data(), std::min(bytes.size(), kSealBytes), bytes.size());
  check_hash(path, bytes, hash);
  return bytes;
}

}  // namespace gouge
