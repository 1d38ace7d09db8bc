#include "io/atomic_file.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"

namespace pfc {
namespace {

// The temporary file being written, removed if a signal ends the process.
char g_pending_tmp[4096] = {0};

void remove_pending_and_reraise(int sig) {
  if (g_pending_tmp[0]) ::unlink(g_pending_tmp);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void install_cleanup_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) std::signal(sig, remove_pending_and_reraise);
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

void write_file_atomic(const std::string& path, const std::string& bytes) {
  if (path == "-") {
    std::cout.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    std::cout.flush();
    if (!std::cout) throw Error("cannot write to stdout");
    return;
  }
  install_cleanup_handlers();
  const std::string tmp = path + "." + std::to_string(::getpid()) + ".tmp";
  if (tmp.size() >= sizeof(g_pending_tmp)) throw Error("output path too long: '" + path + "'");
  std::strcpy(g_pending_tmp, tmp.c_str());
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) {
    g_pending_tmp[0] = 0;
    throw Error("cannot write '" + path + "': " + errno_text());
  }
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      std::string why = errno_text();
      ::close(fd);
      ::unlink(tmp.c_str());
      g_pending_tmp[0] = 0;
      throw Error("cannot write '" + path + "': " + why);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL && errno != EROFS) {
    std::string why = errno_text();
    ::close(fd);
    ::unlink(tmp.c_str());
    g_pending_tmp[0] = 0;
    throw Error("cannot write '" + path + "': " + why);
  }
  if (::close(fd) != 0) {
    std::string why = errno_text();
    ::unlink(tmp.c_str());
    g_pending_tmp[0] = 0;
    throw Error("cannot write '" + path + "': " + why);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    std::string why = errno_text();
    ::unlink(tmp.c_str());
    g_pending_tmp[0] = 0;
    throw Error("cannot write '" + path + "': " + why);
  }
  g_pending_tmp[0] = 0;
}

std::string read_file(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    if (std::cin.bad()) throw Error("cannot read stdin");
    return ss.str();
  }
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw Error("cannot open '" + path + "': " + errno_text());
  if (S_ISDIR(st.st_mode)) throw Error("cannot open '" + path + "': Is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw Error("cannot open '" + path + "': " + errno_text());
  // Read in one go when the size is known (regular files); pipes and the
  // like grow the buffer as they go.
  std::string bytes;
  size_t size = S_ISREG(st.st_mode) ? static_cast<size_t>(st.st_size) : 0;
  size_t got = 0;
  bytes.resize(size + 1);
  for (;;) {
    const size_t n = std::fread(&bytes[got], 1, bytes.size() - got, f);
    got += n;
    if (got < bytes.size()) break;  // end of file (or an error, checked below)
    bytes.resize(bytes.size() * 2 + 4096);
  }
  const bool failed = std::ferror(f) != 0;
  const std::string why = failed ? errno_text() : std::string();
  std::fclose(f);
  if (failed) throw Error("cannot read '" + path + "': " + why);
  bytes.resize(got);
  return bytes;
}

}  // namespace pfc
