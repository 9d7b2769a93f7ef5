// Threads started once that share out the indices of a loop with its caller, call after
// call. Threads started per call began 0.8-4 ms late on the 2-core VMs while the caller
// was busy (the scheduler queued them behind it). Threads that wait between calls woke
// within microseconds once the caller had run for a while; a call made right after the
// caller itself woke could still wait milliseconds (docs/recognition-history.md, session 30).
#pragma once

#include <algorithm>
#include <atomic>
#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <cstddef>
#include <exception>
#include <latch>
#include <mutex>
#include <optional>

namespace sortcell::global {

class WorkerPool {
 public:
  // `helpers` threads beside the caller's; 0: the caller does all the work.
  explicit WorkerPool(std::size_t helpers) : helpers_(helpers) {
    if (helpers > 0) pool_.emplace(helpers);
  }

  // Calls work(i) for every i in [0, n), on the calling thread and the helpers, each
  // taking the next index as it finishes one; returns when all calls have returned.
  // The first exception a call throws stops the others taking more indices and is
  // rethrown here, once no thread uses this call's locals any more.
  template <class Work>
  void for_each_index(std::size_t n, const Work& work) {
    std::atomic<std::size_t> next{0};
    std::exception_ptr failed;
    std::mutex failing;
    auto run = [&] {
      try {
        for (std::size_t i; (i = next.fetch_add(1)) < n;) work(i);
      } catch (...) {
        next = n;
        const std::lock_guard lock(failing);
        if (!failed) failed = std::current_exception();
      }
    };
    const std::size_t helping = n > 1 ? std::min(helpers_, n - 1) : 0;
    std::latch done(static_cast<std::ptrdiff_t>(helping));
    for (std::size_t t = 0; t < helping; ++t)
      boost::asio::post(*pool_, [&] {
        run();
        done.count_down();
      });
    run();
    done.wait();
    if (failed) std::rethrow_exception(failed);
  }

 private:
  std::size_t helpers_;
  std::optional<boost::asio::thread_pool> pool_;
};

}  // namespace sortcell::global
