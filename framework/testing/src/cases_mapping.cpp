// The mapping slot's cases (kestrel/slots/mapping.hpp, kestrel/obstacle_map.hpp):
// bad scans refused with the map unchanged, snapshots immutable and right
// (against brute force), what is seen free forgotten, insertions safe
// against snapshot queries on other threads.
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "cases.hpp"
#include "kestrel/slots/mapping.hpp"
#include "scenes.hpp"

namespace kestrel::testing {

namespace {

const Vec3 kOrigin(0, 0, 1);

std::vector<Vec3f> sorted_centres(const ObstacleMap& m) {
  std::vector<Vec3f> c = m.centres();
  std::sort(c.begin(), c.end(), [](const Vec3f& a, const Vec3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return c;
}

void must_refuse(Mapping& m, const RegisteredScan& s, const std::string& what) {
  try {
    m.insert(s);
  } catch (const std::invalid_argument&) {
    return;
  } catch (const std::exception& e) {
    fail(what + ": insert() threw " + std::string(e.what()) + ", not std::invalid_argument");
  }
  fail(what + " was inserted: the contract says std::invalid_argument");
}

std::string bad_scan(ConformanceSubject& s) {
  auto m = s.make<Mapping>();
  m->insert(scenes::wall_scan(kOrigin, 4.0, 2.0, 1.0, 0.1));
  const std::vector<Vec3f> before = sorted_centres(*m->obstacles());
  require(!before.empty(), "a wall 4 m ahead left no obstacle in the map");
  RegisteredScan nan_origin = scenes::wall_scan(kOrigin, 3.0, 2.0, 1.0, 0.2);
  nan_origin.origin.x() = std::numeric_limits<double>::quiet_NaN();
  must_refuse(*m, nan_origin, "a scan with a NaN origin");
  RegisteredScan empty;
  empty.t = 0.3;
  empty.origin = kOrigin;
  must_refuse(*m, empty, "an empty scan");
  require(sorted_centres(*m->obstacles()) == before, "a refused scan changed the map");
  return std::to_string(before.size()) + " obstacles kept";
}

std::string snapshot_immutable(ConformanceSubject& s) {
  auto m = s.make<Mapping>();
  m->insert(scenes::wall_scan(kOrigin, 4.0, 2.0, 1.0, 0.1));
  const ObstacleMapPtr snap = m->obstacles();
  const std::vector<Vec3f> before = sorted_centres(*snap);
  const double d_before = snap->distance(Vec3(2.5, 0, 1));
  require(std::abs(snap->stamp() - 0.1) <= 1e-9, "the snapshot's stamp is " + std::to_string(snap->stamp()) +
                                                     ", the newest scan's 0.1");
  m->insert(scenes::wall_scan(kOrigin, 2.5, 2.0, 1.0, 0.2));
  require(sorted_centres(*snap) == before && snap->distance(Vec3(2.5, 0, 1)) == d_before,
          "a snapshot changed when a scan was inserted after it was taken");
  const ObstacleMapPtr next = m->obstacles();
  require(std::abs(next->stamp() - 0.2) <= 1e-9, "the next snapshot's stamp is " + std::to_string(next->stamp()) +
                                                     ", the newest scan's 0.2");
  require(next->distance(Vec3(2.5, 0, 1)) < d_before, "the next snapshot does not hold the nearer wall");
  return "";
}

std::string brute_force(ConformanceSubject& s) {
  auto m = s.make<Mapping>();
  {
    const ObstacleMapPtr empty = m->obstacles();
    Vec3 c;
    double d = 0;
    require(std::isinf(empty->distance(Vec3(1, 2, 3))) && !empty->nearest(Vec3(1, 2, 3), &c, &d),
            "an empty map's distance is not +infinity, or nearest() found something");
  }
  for (int k = 0; k < 3; ++k) m->insert(scenes::wall_scan(kOrigin + Vec3(0, 0.3 * k, 0), 3.0 + k, 2.0, 1.5, 0.1 * (k + 1)));
  const ObstacleMapPtr snap = m->obstacles();
  const std::vector<Vec3f>& cs = snap->centres();
  require(!cs.empty(), "three walls left no obstacle in the map");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 p(u(rng), u(rng), 0.5 * u(rng));
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3f& c : cs) best = std::min(best, (c.cast<double>() - p).norm());
    const double d = snap->distance(p);
    Vec3 c;
    double dn = 0;
    require(snap->nearest(p, &c, &dn), "nearest() found nothing in a map of " + std::to_string(cs.size()) + " centres");
    worst = std::max({worst, std::abs(d - best), std::abs(dn - best)});
    require(std::abs(d - best) <= 1e-4 && std::abs(dn - best) <= 1e-4 && std::abs((c - p).norm() - best) <= 1e-4,
            "at " + str(p) + ": distance " + std::to_string(d) + ", nearest " + std::to_string(dn) +
                ", brute force over centres() " + std::to_string(best));
  }
  std::ostringstream os;
  os << "500 points over " << cs.size() << " centres, worst difference " << worst << " m";
  return os.str();
}

// An obstacle that later scans see through (their rays end beyond it) is
// forgotten: the map is of what is there now.
std::string seen_free_forgets(ConformanceSubject& s) {
  auto m = s.make<Mapping>();
  const Vec3 there(3.0, 0, 1);
  double t = 0;
  for (int k = 0; k < 10; ++k) m->insert(scenes::wall_scan(kOrigin, 3.0, 1.0, 0.6, t += 0.1));
  const double d0 = m->obstacles()->distance(there);
  require(d0 <= m->obstacles()->resolution(), "a wall scanned 10 times is not in the map (" + std::to_string(d0) + " m)");
  int scans = 0;
  double d = d0;
  for (; scans < 100 && d < 1.0; ++scans) {
    m->insert(scenes::wall_scan(kOrigin, 6.0, 2.0, 1.2, t += 0.1));  // through where the wall was
    d = m->obstacles()->distance(there);
  }
  require(d >= 1.0, "100 scans seeing through where a wall was, and it is still in the map (" + std::to_string(d) + " m)");
  return "forgotten after " + std::to_string(scans) + " scans";
}

// The flight loop's threads (docs/writing-a-plugin.md, "Threads"): the
// mapping worker inserts and takes snapshots, one call at a time; planning
// and the guard query the latest snapshot on threads of their own, at the
// same time as each other and as the next insertion. A snapshot built
// lazily on its first query must be safe for two first queries at once.
std::string concurrent(ConformanceSubject& s) {
  auto m = s.make<Mapping>();
  m->insert(scenes::wall_scan(kOrigin, 4.0, 2.0, 1.0, 0.0));
  std::mutex latest_mutex;
  ObstacleMapPtr latest = m->obstacles();
  std::atomic<bool> done{false};
  std::string writer_error;
  std::thread writer([&] {
    try {
      for (int k = 1; k <= 40; ++k) {
        m->insert(scenes::wall_scan(kOrigin + Vec3(0, 0.1 * (k % 5), 0), 3.0 + 0.25 * (k % 7), 2.0, 1.0, 0.1 * k));
        ObstacleMapPtr snap = m->obstacles();
        size_t occ = 0, fr = 0;
        m->counts(&occ, &fr);
        std::lock_guard<std::mutex> lock(latest_mutex);
        latest = std::move(snap);
      }
    } catch (const std::exception& e) {
      writer_error = e.what();
    }
    done = true;
  });
  std::atomic<long> queries{0};
  std::string reader_error[2];
  auto reader = [&](int id) {
    std::mt19937 rng(3 + id);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    try {
      while (!done || queries < 400) {
        ObstacleMapPtr snap;
        {
          std::lock_guard<std::mutex> lock(latest_mutex);
          snap = latest;
        }
        const Vec3 p(u(rng), u(rng), u(rng));
        const double d = snap->distance(p);
        Vec3 c;
        double dn = 0;
        const bool found = snap->nearest(p, &c, &dn);
        if (!(d >= 0.0) || (found && std::abs(dn - d) > 1e-6))
          reader_error[id] = "inconsistent answers at " + str(p) + ": distance " + std::to_string(d) + ", nearest " +
                             std::to_string(dn);
        ++queries;
      }
    } catch (const std::exception& e) {
      reader_error[id] = e.what();
    }
  };
  std::thread r0(reader, 0), r1(reader, 1);
  writer.join();
  r0.join();
  r1.join();
  require(writer_error.empty(), "insert() while snapshots were queried on other threads threw: " + writer_error);
  for (const auto& e : reader_error) require(e.empty(), "querying snapshots while insert() ran: " + e);
  return std::to_string(queries.load()) + " queries on two threads during 40 insertions";
}

}  // namespace

void add_mapping_cases(std::vector<ConformanceCase>& out) {
  out.push_back({"mapping.bad_scan.rejected_unchanged",
                 "a NaN origin or an empty scan: std::invalid_argument, the map unchanged", true, bad_scan});
  out.push_back({"mapping.snapshot.immutable",
                 "a snapshot never changes; its stamp is the newest scan's; the next one holds what came since", true,
                 snapshot_immutable});
  out.push_back({"mapping.distance.matches_brute_force",
                 "distance() and nearest() agree with brute force over centres() (1e-4 m); an empty map: +inf", true,
                 brute_force});
  out.push_back({"mapping.cleared_window.forgets", "an obstacle that later scans see through leaves the map", true,
                 seen_free_forgets});
  out.push_back({"mapping.concurrent.insert_and_query_safe",
                 "snapshots queried on two threads at once while insert() and obstacles() run on a third", true,
                 concurrent});
}

}  // namespace kestrel::testing
