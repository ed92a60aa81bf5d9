// A live session (server/live_session.hpp): the order of its control calls and its start.
#include "server/live_session.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>
#include <optional>

#include "tests/support/run_specs.hpp"

using namespace eelab;
using namespace eelab::server;

using eelab::test::slow_run;

// The race the ShutdownCancelsRunningAndQueued test once lost under TSan: RunManager registers a
// session, then starts it; a stop in between (shutdown, DELETE) reached the session before its
// driver existed and was answered "not started yet" and dropped, so the run went on to complete.
// Here the stop is made to come first, deterministically.
TEST(LiveSession, AStopBeforeTheStartIsKeptAndEndsTheRunCancelled) {
  boost::asio::io_context io;
  std::optional<RunStatus> status;
  std::string stop_answer = "not called";
  auto session = std::make_shared<LiveSession>(
      io, "early", slow_run(), SessionLimits{},
      [&](const std::string&, const RunSpec&, const RunResult& r) { status = r.status; }, [] {});
  session->control(LiveSession::Action::stop, [&](std::string e) { stop_answer = std::move(e); });
  session->start();
  io.run();
  EXPECT_EQ(stop_answer, "");
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, RunStatus::cancelled);
}
