#include "kestrel/recorder.hpp"

#include "kestrel/thread_nice.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

namespace kestrel {
namespace {
template <class T>
void put(std::string& b, T v) {
  b.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
int16_t q16(float v) {
  const double q = std::round(v / kScanPosUnit);
  return static_cast<int16_t>(std::max(-32768.0, std::min(32767.0, q)));
}

std::string encode_scan(const Scan& scan) {
  std::string b;
  b.reserve(36 + scan.points.size() * 12);
  b.append("KSCN", 4);
  put<uint32_t>(b, 1);
  put<uint64_t>(b, scan.seq);
  put<double>(b, scan.stamp);
  put<double>(b, scan.period);
  put<uint32_t>(b, static_cast<uint32_t>(scan.points.size()));
  for (const auto& p : scan.points) {
    put<int16_t>(b, q16(p.x));
    put<int16_t>(b, q16(p.y));
    put<int16_t>(b, q16(p.z));
    put<uint16_t>(b, static_cast<uint16_t>(std::min(65535.0, std::max(0.0, std::round(p.time / kScanTimeUnit)))));
    put<uint8_t>(b, static_cast<uint8_t>(std::min(255.0f, std::max(0.0f, p.intensity))));
    put<uint8_t>(b, static_cast<uint8_t>(std::min<int>(255, p.ring)));
    put<uint16_t>(b, p.column);
  }
  return b;
}

}  // namespace

Recorder::Recorder(const std::string& dir, double flush_period_s, int scan_decimation, int nice)
    : dir_(dir), flush_period_(flush_period_s), decimation_(scan_decimation) {
  std::filesystem::create_directories(dir);
  jsonl_ = std::fopen((dir + "/flight.jsonl").c_str(), "w");
  scans_ = std::fopen((dir + "/scans.bin").c_str(), "wb");
  timing_ = std::fopen((dir + "/timing.jsonl").c_str(), "w");
  if (!jsonl_ || !scans_ || !timing_) {
    for (FILE* f : {jsonl_, scans_, timing_})
      if (f) std::fclose(f);
    throw std::runtime_error("cannot create the flight recording in '" + dir + "'");
  }
  thread_ = std::thread([this, nice] {
    leave_realtime_this_thread();
    name_this_thread("kestrel-rec");
    if (nice != 0) nice_this_thread(nice);
    writer();
  });
}

Recorder::~Recorder() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_one();
  thread_.join();  // the writer writes what is left before it ends
  std::fclose(jsonl_);
  std::fclose(scans_);
  std::fclose(timing_);
}

void Recorder::writer() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::max(0.01, flush_period_)));
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    wake_.wait_for(lock, period, [this] { return stop_ || flush_asked_ != flush_done_; });
    const bool stopping = stop_;
    const uint64_t asked = flush_asked_;
    std::swap(spare_, pending_);  // the loop appends to last round's emptied buffers
    lock.unlock();
    write_out(spare_);  // outside the lock: the loop keeps appending meanwhile
    spare_.clear();
    lock.lock();
    flush_done_ = asked;
    flushed_.notify_all();
    if (stopping && pending_.empty()) return;
  }
}

void Recorder::Pending::clear() {
  jsonl.clear();
  scans.clear();
  timing.clear();
}

void Recorder::write_out(Pending& p) {
  auto put_file = [this](FILE* f, const std::string& b, const char* name) {
    if (b.empty()) return;
    if (std::fwrite(b.data(), 1, b.size(), f) != b.size() && !warned_) {
      warned_ = true;
      std::cerr << "kestrel: warning: cannot write to " << dir_ << "/" << name << " (disk full?)\n";
    }
  };
  for (Chunk& c : p.jsonl) {
    put_file(jsonl_, c.bytes, "flight.jsonl");
    if (c.later) put_file(jsonl_, c.later(), "flight.jsonl");
    if (c.layout && c.layout->timing) put_file(timing_, record_line(*c.layout, c.t, c.numbers.data(), c.texts), "timing.jsonl");
    else if (c.layout) put_file(jsonl_, record_line(*c.layout, c.t, c.numbers.data(), c.texts), "flight.jsonl");
  }
  for (const ScanPtr& scan : p.scans) put_file(scans_, encode_scan(*scan), "scans.bin");
  put_file(timing_, p.timing, "timing.jsonl");
  std::fflush(jsonl_);
  std::fflush(scans_);
  std::fflush(timing_);
}

void Recorder::flush() {
  std::unique_lock<std::mutex> lock(mu_);
  const uint64_t ticket = ++flush_asked_;
  wake_.notify_one();
  flushed_.wait(lock, [&] { return flush_done_ >= ticket; });
}

namespace {
std::string json_line(const std::string& channel, double t, const Json& fields) {
  Json j = Json::object();
  j["t"] = t;
  j["ch"] = channel;
  for (auto it = fields.begin(); it != fields.end(); ++it) j[it.key()] = it.value();
  // NaN is not JSON: record it as null rather than lose the line.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
}
}  // namespace

void Recorder::write_timing(const std::string& channel, double t, const Json& fields) {
  if (std::this_thread::get_id() == watched_.load(std::memory_order_relaxed)) ++json_on_watched_;
  Json j = fields;
  j["t"] = t;
  j["ch"] = channel;
  const std::string line = j.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n";
  std::lock_guard<std::mutex> lock(mu_);
  pending_.timing += line;
}

void Recorder::write(const std::string& channel, double t, const Json& fields) {
  if (std::this_thread::get_id() == watched_.load(std::memory_order_relaxed)) ++json_on_watched_;
  const std::string line = json_line(channel, t, fields);
  std::lock_guard<std::mutex> lock(mu_);
  if (pending_.jsonl.empty() || pending_.jsonl.back().later || pending_.jsonl.back().layout) pending_.jsonl.emplace_back();
  pending_.jsonl.back().bytes += line;
}

void Recorder::write_record(const RecordLayout& layout, double t, std::initializer_list<double> numbers,
                            std::initializer_list<std::string_view> texts) {
  std::lock_guard<std::mutex> lock(mu_);
  Chunk& c = pending_.jsonl.emplace_back();
  c.layout = &layout;
  c.t = t;
  std::copy_n(numbers.begin(), std::min(numbers.size(), c.numbers.size()), c.numbers.begin());
  c.texts.assign(texts);
}

void Recorder::write_later(const std::string& channel, double t, std::function<Json()> fields) {
  std::lock_guard<std::mutex> lock(mu_);
  if (pending_.jsonl.empty() || pending_.jsonl.back().later || pending_.jsonl.back().layout) pending_.jsonl.emplace_back();
  pending_.jsonl.back().later = [channel, t, fields = std::move(fields)] { return json_line(channel, t, fields()); };
}

bool Recorder::keeps_next_scan() {
  if (decimation_ <= 0) return false;
  return scan_count_++ % static_cast<uint64_t>(decimation_) == 0;
}

void Recorder::write_scan(const Scan& scan) {
  if (!keeps_next_scan()) return;
  auto copy = std::make_shared<const Scan>(scan);
  std::lock_guard<std::mutex> lock(mu_);
  pending_.scans.push_back(std::move(copy));
}

void Recorder::write_scan(ScanPtr scan) {
  if (!keeps_next_scan()) return;
  std::lock_guard<std::mutex> lock(mu_);
  pending_.scans.push_back(std::move(scan));
}

}  // namespace kestrel
