// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers every reader of user input shares: `num4` formats a derived number, `cut` shortens a name, value or path echoed in
// a message (a 200,000-character name must not give a 200,000-character message), and
// `regular_file_problem` says why a path is not a regular file (missing, a directory, a device
// or pipe, a link to one) before anything reads it, so that /dev/zero is refused unread.
#pragma once
#include <sys/stat.h>

#include <cstddef>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>

namespace gouge {

// A derived number for a message, to 4 significant digits: "1.235e-07".
inline std::string num4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// `text` cut to `max` characters: the head, then "... (N characters)" when cut.
inline std::string cut(std::string_view text, std::size_t max = 200) {
  if (text.size() <= max) return std::string(text);
  return std::string(text.substr(0, max)) + "... (" + std::to_string(text.size()) + " characters)";
}

// `text` cut as above, in single quotes: the form paths and names take in messages.
inline std::string quote_cut(std::string_view text, std::size_t max = 200) {
  std::string out = "'";  // (not "'" + cut(...): GCC 12 warns, -Wrestrict, a false positive)
  out += cut(text, max);
  return out += '\'';
}

// Empty when `path` is a regular file (links followed); otherwise what it is instead, as a
// phrase that completes "scene file 'X' ...": "does not exist", "is a directory",
// "is a character device", ... and "(a symbolic link to one)" when a link led there.
inline std::optional<std::string> regular_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::string("does not exist or cannot be reached");
  if (S_ISREG(st.st_mode)) return std::nullopt;
  std::string what;
  if (S_ISDIR(st.st_mode))
    what = "is a directory";
  else if (S_ISCHR(st.st_mode))
    what = "is a character device";
  else if (S_ISBLK(st.st_mode))
    what = "is a block device";
  else if (S_ISFIFO(st.st_mode))
    what = "is a pipe";
  else if (S_ISSOCK(st.st_mode))
    what = "is a socket";
  else
    what = "is not a regular file";
  struct stat lst {};
  if (::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode)) what += " (through a symbolic link)";
  return what + ", not a regular file";
}

}  // namespace gouge
