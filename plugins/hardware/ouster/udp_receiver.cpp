// Live UDP input (see udp_receiver.hpp).
#include "udp_receiver.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace kestrel::ouster {

namespace {
constexpr size_t kMaxDatagram = 65536;
}

UdpFeed::UdpFeed(const std::vector<uint16_t>& ports, const std::string& address) {
  try {
    open(ports, address);
  } catch (...) {
    for (const Socket& s : sockets_) ::close(s.fd);
    throw;
  }
}

void UdpFeed::open(const std::vector<uint16_t>& ports, const std::string& address) {
  for (const uint16_t port : ports) {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (fd < 0) throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
    sockets_.push_back({fd, port});
    const int reuse = 1, rcvbuf = 8 << 20;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &reuse, sizeof reuse);
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);  // capped by net.core.rmem_max
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    if (!address.empty() && ::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1)
      throw std::runtime_error("bind address '" + address + "' is not an IPv4 address");
    if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
      throw std::runtime_error("cannot bind UDP port " + std::to_string(port) + ": " + std::strerror(errno));
    if (::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK) != 0)
      throw std::runtime_error("cannot make UDP port " + std::to_string(port) + " non-blocking");
  }
}

UdpFeed::~UdpFeed() {
  for (const Socket& s : sockets_) ::close(s.fd);
}

bool UdpFeed::next(Datagram* out) {
  for (size_t k = 0; k < sockets_.size(); ++k) {
    const Socket& s = sockets_[(turn_ + k) % sockets_.size()];
    out->payload.resize(kMaxDatagram);
    const ssize_t n = ::recv(s.fd, out->payload.data(), out->payload.size(), 0);
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
      throw std::runtime_error("UDP port " + std::to_string(s.port) + ": " + std::strerror(errno));
    }
    out->payload.resize(size_t(n));
    out->port = s.port;
    out->record = ++received_;
    turn_ = (turn_ + k + 1) % sockets_.size();
    return true;
  }
  return false;
}

}  // namespace kestrel::ouster
