#pragma once
// The loop of every io and worker thread: runs an io_context until it stops. An exception that
// a handler lets out (io_context::run passes it on) is logged and the loop goes on, so no
// handler's exception ever reaches std::terminate.
#include <boost/asio/io_context.hpp>
#include <iostream>

namespace eelab::server {

inline void run_io_loop(boost::asio::io_context& io, const char* what) {
  for (;;) {
    try {
      io.run();
      return;
    } catch (const std::exception& e) {
      std::cerr << "eelab serve: " << what << " caught: " << e.what() << "\n";
    } catch (...) {
      std::cerr << "eelab serve: " << what << " caught an unknown exception\n";
    }
  }
}

}  // namespace eelab::server
