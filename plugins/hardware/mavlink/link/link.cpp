#include "link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>

namespace kestrel::mavlink {
namespace {

std::string os_error(const std::string& what) { return what + ": " + std::strerror(errno); }

/// A file descriptor closed with its owner.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

sockaddr_in resolve(const std::string& host, int port, const std::string& url) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (host.empty() || host == "0.0.0.0") {
    a.sin_addr.s_addr = htonl(INADDR_ANY);
    return a;
  }
  if (inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{}, *res = nullptr;
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &res) != 0 || !res)
    throw std::runtime_error("mavlink connection '" + url + "': cannot resolve host '" + host + "'");
  a.sin_addr = reinterpret_cast<sockaddr_in*>(res->ai_addr)->sin_addr;
  freeaddrinfo(res);
  return a;
}

class UdpLink final : public Link {
 public:
  UdpLink(const std::string& url, const std::string& host, int port, bool listen)
      : url_(url), fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0)) {
    if (fd_.get() < 0) throw std::runtime_error(os_error("mavlink connection '" + url + "': socket"));
    if (listen) {
      const sockaddr_in a = resolve(host, port, url);
      if (::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
        throw std::runtime_error(os_error("mavlink connection '" + url + "': cannot listen on port " + std::to_string(port)));
    } else {
      peer_ = resolve(host, port, url);
      has_peer_ = true;
    }
  }
  bool send(const std::vector<uint8_t>& bytes) override {
    if (!has_peer_) return false;  // listening: nobody has spoken yet
    return ::sendto(fd_.get(), bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_) ==
           static_cast<ssize_t>(bytes.size());
  }
  void receive(std::vector<uint8_t>& out) override {
    uint8_t buf[2048];
    for (;;) {
      sockaddr_in from{};
      socklen_t len = sizeof from;
      const ssize_t n = ::recvfrom(fd_.get(), buf, sizeof buf, 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) return;  // EAGAIN: drained (errors are a silent link, which the heartbeat timeout sees)
      out.insert(out.end(), buf, buf + n);
      // Listening, the autopilot is whoever spoke last: it may restart on a new port.
      if (listening()) {
        peer_ = from;
        has_peer_ = true;
      }
    }
  }
  std::string describe() const override { return url_; }

 private:
  bool listening() const { return url_.rfind("udp://", 0) == 0; }
  std::string url_;
  Fd fd_;
  sockaddr_in peer_{};
  bool has_peer_ = false;
};

speed_t baud_constant(int baud, const std::string& url) {
  static const std::map<int, speed_t> rates = {{9600, B9600},     {19200, B19200},   {38400, B38400},
                                               {57600, B57600},   {115200, B115200}, {230400, B230400},
                                               {460800, B460800}, {500000, B500000}, {921600, B921600},
                                               {1000000, B1000000}, {1500000, B1500000}, {2000000, B2000000},
                                               {3000000, B3000000}};
  auto it = rates.find(baud);
  if (it == rates.end())
    throw std::invalid_argument("mavlink connection '" + url + "': unsupported baud rate " + std::to_string(baud));
  return it->second;
}

class SerialLink final : public Link {
 public:
  SerialLink(const std::string& url, const std::string& device, int baud)
      : url_(url), fd_(::open(device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC)) {
    if (fd_.get() < 0) throw std::runtime_error(os_error("mavlink connection '" + url + "': cannot open " + device));
    termios tio{};
    if (tcgetattr(fd_.get(), &tio) != 0) throw std::runtime_error(os_error("mavlink connection '" + url + "': " + device + " is not a serial line"));
    // Raw 8N1, whatever the port's last user left: cfmakeraw clears neither
    // CSTOPB (8N2) nor IXOFF/IXANY (the tty would put XON/XOFF bytes among
    // the frames, or resume on any byte).
    cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    tio.c_cflag &= ~(CRTSCTS | CSTOPB);
    tio.c_iflag &= ~(IXOFF | IXANY);
    const speed_t s = baud_constant(baud, url);
    cfsetispeed(&tio, s);
    cfsetospeed(&tio, s);
    if (tcsetattr(fd_.get(), TCSANOW, &tio) != 0) throw std::runtime_error(os_error("mavlink connection '" + url + "': tcsetattr"));
  }
  bool send(const std::vector<uint8_t>& bytes) override {
    return ::write(fd_.get(), bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size());
  }
  void receive(std::vector<uint8_t>& out) override {
    uint8_t buf[1024];
    ssize_t n;
    while ((n = ::read(fd_.get(), buf, sizeof buf)) > 0) out.insert(out.end(), buf, buf + n);
  }
  std::string describe() const override { return url_; }

 private:
  std::string url_;
  Fd fd_;
};

/// "HOST:PORT" (HOST may be empty) -> host, port.
std::pair<std::string, int> host_port(const std::string& rest, const std::string& url) {
  const size_t colon = rest.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument("mavlink connection '" + url + "': no port (want HOST:PORT)");
  int port = 0;
  try {
    port = std::stoi(rest.substr(colon + 1));
  } catch (const std::exception&) {
    port = 0;
  }
  if (port < 0 || port > 65535) throw std::invalid_argument("mavlink connection '" + url + "': bad port");
  return {rest.substr(0, colon), port};
}

}  // namespace

std::unique_ptr<Link> open_link(const std::string& url) {
  auto starts = [&](const char* p) { return url.rfind(p, 0) == 0; };
  if (starts("udp://")) {
    auto [host, port] = host_port(url.substr(6), url);
    return std::make_unique<UdpLink>(url, host, port, true);
  }
  if (starts("udpout://")) {
    auto [host, port] = host_port(url.substr(9), url);
    if (port == 0) throw std::invalid_argument("mavlink connection '" + url + "': bad port (0: where to?)");
    return std::make_unique<UdpLink>(url, host, port, false);
  }
  if (starts("serial://")) {
    std::string rest = url.substr(9);
    int baud = 921600;
    // The baud rate is the digits after the last colon, if all are digits: udev's
    // by-path names hold colons of their own (pci-0000:00:14.0-usb-0:2:1.0-port0).
    const size_t colon = rest.rfind(':');
    const std::string tail = colon == std::string::npos ? std::string() : rest.substr(colon + 1);
    if (!tail.empty() && tail.size() <= 8 && tail.find_first_not_of("0123456789") == std::string::npos) {
      baud = std::stoi(tail);
      rest = rest.substr(0, colon);
    }
    return std::make_unique<SerialLink>(url, rest, baud);
  }
  throw std::invalid_argument("mavlink connection '" + url +
                              "': unknown scheme (want udp://[HOST]:PORT, udpout://HOST:PORT or serial:///dev/DEVICE[:BAUD])");
}

}  // namespace kestrel::mavlink
