#pragma once
// The small thread pool where request handlers that may wait run (store reads and writes,
// a session's answer, exports), so that no io thread ever waits: the io thread posts the work
// here and the answer goes back to the connection's executor. Its size (--blocking-threads)
// bounds how many such handlers run at once; simulations never run here (they share the
// --workers CPU budget, server/cpu_budget.hpp).
#include <boost/asio/post.hpp>
#include <boost/asio/thread_pool.hpp>
#include <functional>
#include <iostream>

namespace eelab::server {

class BlockingPool {
 public:
  explicit BlockingPool(int threads) : pool_(static_cast<std::size_t>(threads)) {}
  ~BlockingPool() { join(); }
  // Runs `work` on a pool thread; an exception it lets out is logged, never lost in the pool.
  void post(std::function<void()> work) {
    boost::asio::post(pool_, [w = std::move(work)] {
      try {
        w();
      } catch (const std::exception& e) {
        std::cerr << "eelab serve: a blocking task failed: " << e.what() << "\n";
      } catch (...) {
        std::cerr << "eelab serve: a blocking task failed\n";
      }
    });
  }
  // Waits for the work posted so far (the server stops taking requests first).
  void join() { pool_.join(); }

 private:
  boost::asio::thread_pool pool_;
};

}  // namespace eelab::server
