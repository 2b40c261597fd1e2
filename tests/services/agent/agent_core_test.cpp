// The vehicle agent's delivery state machine without DDS: sends on a matched reader,
// resends after the interval or on a new reader, drops acked passes, paces in real time.
// Time is given to step(), so nothing here sleeps.
#include <gtest/gtest.h>

#include <unistd.h>

#include <map>

#include "roadfleet/services/pass_convert.h"
#include "roadfleet/vehicle_agent/agent_core.h"

using namespace roadfleet;
using namespace roadfleet::services;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = AgentCore::Clock;

namespace {

const std::vector<Pass>& source() {  // 4 passes of 4 vehicles
  static const auto p = load_source_passes("simulate", "",
                                           fs::path(ROADFLEET_SOURCE_DIR) / "tests/services/e2e/small_scenario.yaml");
  return p;
}

fleet::PassAck ack(const Pass& p, bool accepted, const std::string& reason = "") {
  fleet::PassAck a;
  a.pass_id(dds_pass_id(p));
  a.vehicle_id(p.vehicle_id);
  a.accepted(accepted);
  a.reason(reason);
  a.solver_id("solver-test");
  return a;
}

class AgentCoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(source().size(), 4u);
    file_ = fs::temp_directory_path() / ("rf_agent_core_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".sqlite");
    remove_files();
    spool_ = std::make_unique<PassSpool>(file_);
  }
  void TearDown() override {
    spool_.reset();
    remove_files();
  }
  void remove_files() {
    for (const char* ext : {"", "-wal", "-shm"}) fs::remove(file_.string() + ext);
  }
  /// Chunks written, by pass id, in order.
  std::vector<std::string> written_ids() const {
    std::vector<std::string> v;
    for (const auto& c : written_)
      if (c.chunk_index() == 0) v.push_back(c.pass_id());
    return v;
  }
  AgentCore::ChunkWriter recorder() {
    return [this](const fleet::Pass& c) {
      if (fail_writes_) return false;
      written_.push_back(c);
      return true;
    };
  }
  fs::path file_;
  std::unique_ptr<PassSpool> spool_;
  std::vector<fleet::Pass> written_;
  bool fail_writes_ = false;
};

}  // namespace

TEST_F(AgentCoreTest, SendsOnlyWithAReaderAndResendsAfterTheIntervalOrANewReader) {
  AgentSettings s;
  s.agent_id = "agent-test";
  s.resend_interval_s = 30.0;
  s.max_chunk_samples = 1000;
  AgentCore core(*spool_, source(), s, recorder());
  const auto t0 = Clock::now();

  // No reader: every pass is spooled, nothing is sent.
  AgentStatus st = core.step(t0, 0);
  EXPECT_EQ(st.pending, 4u);
  EXPECT_EQ(st.source_remaining, 0u);
  EXPECT_TRUE(written_.empty());
  EXPECT_FALSE(st.done());

  // A reader: each pass once, in chunks of at most 1000 samples.
  st = core.step(t0 + 1s, 1);
  EXPECT_EQ(st.published, 4.0);
  ASSERT_EQ(written_ids().size(), 4u);
  std::size_t samples = 0, expected = 0;
  for (const auto& c : written_) {
    EXPECT_LE(c.accel_z_mps2().size(), 1000u);
    EXPECT_EQ(c.agent_id(), "agent-test");
    samples += c.accel_z_mps2().size();
  }
  for (const auto& p : source()) expected += p.size();
  EXPECT_EQ(samples, expected);

  // Same reader, within the interval: nothing again.
  written_.clear();
  core.step(t0 + 20s, 1);
  EXPECT_TRUE(written_.empty());

  // Two passes get their verdicts; the other two are resent once the interval is over.
  core.on_ack(ack(source()[0], true));
  core.on_ack(ack(source()[1], false, "sample rate"));
  st = core.step(t0 + 32s, 1);
  EXPECT_EQ(st.acked, 1.0);
  EXPECT_EQ(st.rejected, 1.0);
  EXPECT_EQ(st.pending, 2u);
  EXPECT_EQ(st.accepted_total, 1u);
  EXPECT_EQ(st.rejected_total, 1u);
  EXPECT_EQ(written_ids(), (std::vector<std::string>{dds_pass_id(source()[2]), dds_pass_id(source()[3])}));
  EXPECT_EQ(st.published, 6.0);

  // A second reader (e.g. a restarted solver) makes every unacked pass due at once.
  written_.clear();
  core.step(t0 + 33s, 2);
  EXPECT_EQ(written_ids().size(), 2u);
  written_.clear();
  core.step(t0 + 34s, 2);  // same readers: not again
  EXPECT_TRUE(written_.empty());

  // A repeated verdict changes nothing; the last verdicts finish the delivery.
  core.on_ack(ack(source()[0], true));
  core.on_ack(ack(source()[2], true));
  core.on_ack(ack(source()[3], true));
  st = core.step(t0 + 35s, 2);
  EXPECT_EQ(st.acked, 3.0);
  EXPECT_EQ(st.pending, 0u);
  EXPECT_TRUE(st.done());
  const auto counters = st.health_counters();
  ASSERT_EQ(counters.size(), 8u);
  EXPECT_EQ(counters[0], (std::pair<std::string, double>{"spooled", 0.0}));
  EXPECT_EQ(counters[1], (std::pair<std::string, double>{"published", 8.0}));
}

TEST_F(AgentCoreTest, IgnoresVerdictsForOtherVehiclesAndRetriesFailedWrites) {
  const auto& mine = source()[1];
  AgentSettings s;
  s.vehicle_id = mine.vehicle_id;
  AgentCore core(*spool_, {mine}, s, recorder());
  const auto t0 = Clock::now();
  fail_writes_ = true;
  AgentStatus st = core.step(t0, 1);
  EXPECT_EQ(st.published, 0.0);
  EXPECT_EQ(st.pending, 1u);
  fail_writes_ = false;
  st = core.step(t0 + 1s, 1);  // tried again at once, not after the interval
  EXPECT_EQ(st.published, 1.0);
  EXPECT_EQ(written_ids(), std::vector<std::string>{dds_pass_id(mine)});

  fleet::PassAck other = ack(mine, true);
  other.vehicle_id("veh-99");
  core.on_ack(other);
  st = core.step(t0 + 2s, 1);
  EXPECT_EQ(st.acked, 0.0);
  EXPECT_EQ(st.pending, 1u);
  core.on_ack(ack(mine, true));
  EXPECT_TRUE(core.step(t0 + 3s, 1).done());
}

TEST_F(AgentCoreTest, RealtimeReleasesEachPassAfterThePreviousOnesDuration) {
  AgentSettings s;
  s.realtime = true;
  AgentCore core(*spool_, source(), s, recorder());
  const auto t0 = Clock::now();
  const auto duration = [](const Pass& p) {
    return std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(static_cast<double>(p.size()) * p.sample_interval_s()));
  };
  ASSERT_GT(duration(source()[0]), 1s);
  EXPECT_EQ(core.step(t0, 0).source_remaining, 3u);
  EXPECT_EQ(core.step(t0 + duration(source()[0]) - 1ms, 0).source_remaining, 3u);
  const auto t1 = t0 + duration(source()[0]);
  AgentStatus st = core.step(t1, 0);
  EXPECT_EQ(st.source_remaining, 2u);
  EXPECT_EQ(st.pending, 2u);
  EXPECT_EQ(core.step(t1 + duration(source()[1]), 0).source_remaining, 1u);
}

TEST_F(AgentCoreTest, StopEndsASendingRound) {
  AgentCore core(*spool_, source(), AgentSettings{}, recorder());
  int asked = 0;
  const AgentStatus st = core.step(Clock::now(), 1, [&] { return ++asked > 2; });
  EXPECT_EQ(st.published, 2.0);
  EXPECT_EQ(written_ids().size(), 2u);
}

// Issue 9: the spool's size limit. Passes beyond it wait in the source, in order, and are
// spooled as acks make room; nothing is dropped, and the health counters say so.
TEST_F(AgentCoreTest, SpoolLimitKeepsPassesInTheSourceUntilAcksMakeRoom) {
  std::vector<std::uint64_t> bytes;  // each pass's size in the spool
  {
    PassSpool probe(file_.string() + ".probe.sqlite");
    for (const auto& p : source()) {
      const std::uint64_t before = probe.counts().pending_bytes;
      probe.add(p);
      bytes.push_back(probe.counts().pending_bytes - before);
    }
  }
  for (const char* ext : {"", "-wal", "-shm"}) fs::remove(file_.string() + ".probe.sqlite" + ext);
  ASSERT_GT(bytes[0], 100000u);  // ~15000 samples of text
  AgentSettings s;
  s.spool_limit_bytes = std::max(bytes[0] + bytes[1], bytes[1] + bytes[2]);  // room for two passes, not three
  ASSERT_GT(bytes[2] + bytes[3], bytes[0]);
  AgentCore core(*spool_, source(), s, recorder());
  const auto t0 = Clock::now();
  AgentStatus st = core.step(t0, 0);
  EXPECT_EQ(st.pending, 2u);
  EXPECT_EQ(st.source_remaining, 2u);
  EXPECT_TRUE(st.spool_full);
  EXPECT_EQ(st.spool_full_events, 1.0);
  EXPECT_LE(st.spool_bytes, s.spool_limit_bytes);
  st = core.step(t0 + 1s, 0);  // still full: the same event
  EXPECT_EQ(st.spool_full_events, 1.0);
  const auto counters = st.health_counters();
  const std::map<std::string, double> m(counters.begin(), counters.end());
  EXPECT_EQ(m.at("spool_full"), 1.0);
  EXPECT_EQ(m.at("spool_full_events"), 1.0);
  EXPECT_EQ(m.at("spool_bytes"), static_cast<double>(st.spool_bytes));

  st = core.step(t0 + 2s, 1);  // a reader: the two spooled ones are sent
  EXPECT_EQ(written_ids(), (std::vector<std::string>{dds_pass_id(source()[0]), dds_pass_id(source()[1])}));
  core.on_ack(ack(source()[0], true));
  st = core.step(t0 + 3s, 1);  // room for one more: the third, in source order
  EXPECT_EQ(st.pending, 2u);
  EXPECT_EQ(st.source_remaining, 1u);
  EXPECT_TRUE(st.spool_full);
  core.on_ack(ack(source()[1], true));
  core.on_ack(ack(source()[2], true));
  st = core.step(t0 + 4s, 1);
  EXPECT_FALSE(st.spool_full);
  EXPECT_EQ(st.source_remaining, 0u);
  EXPECT_EQ(st.spool_full_events, 1.0);
  core.on_ack(ack(source()[3], true));
  st = core.step(t0 + 5s, 1);
  EXPECT_TRUE(st.done());
  EXPECT_EQ(st.accepted_total, 4u);  // every pass delivered
  EXPECT_EQ(written_ids().size(), 4u);
}
