#include "sweep_stream.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>

#include "kestrel/thread_nice.hpp"

namespace kestrel::mars {

SweepStream::SweepStream(const ScanSurfelBuilder& builder, int segments, int min_points, int nice_increment)
    : builder_(builder), segments_(segments), min_points_(min_points), nice_(nice_increment) {}

SweepStream::~SweepStream() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  idle_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool SweepStream::offer(const ScanProgress& p) {
  // Without an owner nothing keeps the points alive until the thread reads them.
  if (!p.points || !p.owner || p.count == 0 || !(p.period > 0.0)) return false;
  {
    // Called on the flight loop's thread (SCHED_FIFO under --realtime): it
    // never waits for the stream's lock. A report dropped here only means
    // less is built ahead; the estimate does not depend on it.
    std::unique_lock<std::mutex> lock(mu_, std::try_to_lock);
    if (!lock.owns_lock() || stop_) return false;
    auto same = std::find_if(sweeps_.begin(), sweeps_.end(), [&](const std::shared_ptr<Sweep>& s) {
      return s->latest.seq == p.seq && s->latest.stamp == p.stamp && s->latest.points == p.points;
    });
    if (same != sweeps_.end()) {
      if (p.count <= (*same)->latest.count) return true;
      (*same)->latest.count = p.count;  // the rest is the same sweep's: the thread reads it unlocked
    } else {
      if (!sweeps_.empty() && !(p.stamp > sweeps_.back()->latest.stamp)) return false;  // out of time order: ignored
      auto s = std::make_shared<Sweep>();
      s->latest = p;
      sweeps_.push_back(std::move(s));
      // Sweeps nobody took (dropped, or rejected before process()) go; the thread keeps its own reference.
      constexpr size_t kKept = 3;
      while (sweeps_.size() > kKept) sweeps_.pop_front();
    }
    // Started here, not with the odometry: offline tools and tests never stream.
    if (!thread_.joinable()) thread_ = std::thread([this] { serve(); });
  }
  wake_.notify_one();
  return true;
}

bool SweepStream::has_work(const Sweep& s) {
  return !s.closed && s.usable && (s.latest.count > s.scanned || static_cast<int>(s.surfels.size()) < s.last_seg);
}

void SweepStream::drain() {
  std::unique_lock<std::mutex> lock(mu_);
  idle_.wait(lock, [&] {
    if (working_ || stop_) return stop_;
    return std::none_of(sweeps_.begin(), sweeps_.end(), [](const std::shared_ptr<Sweep>& s) { return has_work(*s); });
  });
}

void SweepStream::serve() {
  // Whoever offered first (the flight loop, SCHED_FIFO under --realtime)
  // passed on its policy: this thread only fills idle time.
  sched_param sp{};
  sp.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  nice_this_thread(nice_);
  std::unique_lock<std::mutex> lock(mu_);
  for (;;) {
    std::shared_ptr<Sweep> s;
    wake_.wait(lock, [&] {
      if (stop_) return true;
      for (const auto& w : sweeps_)
        if (has_work(*w)) return true;
      return false;
    });
    if (stop_) return;
    for (const auto& w : sweeps_)  // the oldest first: it is taken first
      if (has_work(*w)) {
        s = w;
        break;
      }
    const size_t count = s->latest.count;
    working_ = s.get();
    lock.unlock();
    try {
      work_on(s.get(), count);
    } catch (...) {  // out of memory, say: process() builds this sweep itself
      s->usable = false;
    }
    s.reset();  // a sweep dropped meanwhile is freed here, not under the lock
    lock.lock();
    working_ = nullptr;
    idle_.notify_all();
  }
}

bool SweepStream::work_on(Sweep* s, size_t count) {
  // Set by the sweep's first offer and never changed (later offers only raise the count).
  const LidarPoint* pts = s->latest.points;
  const float tmax = odom::max_point_time(s->latest.period);
  if (s->seg_start.empty()) s->seg_start.push_back(0);
  for (size_t k = s->scanned; k < count; ++k) {
    if (odom::bad_point(pts[k], tmax)) {  // process() will reject the scan, naming this point
      s->first_bad = k;
      s->scanned = k + 1;
      s->usable = false;
      return true;
    }
    const int seg = ScanSurfelBuilder::segment_of(pts[k].time, s->latest.period, segments_);
    if (seg < s->last_seg) {  // not in segment order: process() sorts it
      s->scanned = k + 1;
      s->usable = false;
      return true;
    }
    while (s->last_seg < seg) {
      ++s->last_seg;
      s->seg_start.push_back(k);
    }
  }
  s->scanned = std::max(s->scanned, count);
  // A segment is final once a point of a later one has come. One per call,
  // so that take() waits for one segment at most.
  const int b = static_cast<int>(s->surfels.size());
  if (b >= s->last_seg) return false;
  std::vector<ScanSurfel> out;
  builder_.build_segment(pts, nullptr, static_cast<int>(s->seg_start[static_cast<size_t>(b)]),
                         static_cast<int>(s->seg_start[static_cast<size_t>(b) + 1]), b, min_points_, &scratch_, &out);
  s->surfels.push_back(std::move(out));
  return true;
}

SweepStream::Taken SweepStream::take(const Scan& scan) {
  std::unique_lock<std::mutex> lock(mu_);
  for (const auto& s : sweeps_)
    if (s->latest.stamp <= scan.stamp) s->closed = true;
  idle_.wait(lock, [&] { return working_ == nullptr || !working_->closed; });
  Taken t;
  for (const auto& s : sweeps_) {
    const ScanProgress& p = s->latest;
    if (p.seq != scan.seq || p.stamp != scan.stamp || p.period != scan.period || p.points != scan.points.data() ||
        s->scanned > scan.points.size())
      continue;
    t.checked.count = s->scanned;
    t.checked.first_bad = s->first_bad;
    if (s->usable && !s->surfels.empty()) {
      t.segments.segments = static_cast<int>(s->surfels.size());
      t.segments.points = s->seg_start[s->surfels.size()];
      t.segments.surfels = std::move(s->surfels);
      segments_taken_ += static_cast<uint64_t>(t.segments.segments);
    }
    break;
  }
  sweeps_.erase(std::remove_if(sweeps_.begin(), sweeps_.end(), [](const std::shared_ptr<Sweep>& s) { return s->closed; }),
                sweeps_.end());
  idle_.notify_all();  // a drain() waiting on what was just closed
  return t;
}

}  // namespace kestrel::mars
