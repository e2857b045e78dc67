#include "kestrel/thread_nice.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace kestrel {

void leave_realtime_this_thread() {
  int policy = SCHED_OTHER;
  sched_param sp{};
  if (pthread_getschedparam(pthread_self(), &policy, &sp) != 0 || policy == SCHED_OTHER) return;
  sp.sched_priority = 0;
  (void)pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
}

void name_this_thread(const char* name) { (void)pthread_setname_np(pthread_self(), name); }

void nice_this_thread(int increment) {
  leave_realtime_this_thread();  // niced is off the control path: never real-time
  const auto tid = id_t(syscall(SYS_gettid));
  errno = 0;
  const int base = getpriority(PRIO_PROCESS, tid);
  if (errno == 0) (void)setpriority(PRIO_PROCESS, tid, std::min(19, base + increment));
}

}  // namespace kestrel
