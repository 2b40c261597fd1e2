#include "roadfleet/vehicle_agent/agent_core.h"

#include <spdlog/spdlog.h>

#include "roadfleet/services/pass_convert.h"

namespace roadfleet::services {

std::vector<std::pair<std::string, double>> AgentStatus::health_counters() const {
  return {{"spooled", static_cast<double>(pending)},
          {"published", published},
          {"acked", acked},
          {"rejected", rejected},
          {"source_remaining", static_cast<double>(source_remaining)},
          {"spool_bytes", static_cast<double>(spool_bytes)},
          {"spool_full", spool_full ? 1.0 : 0.0},
          {"spool_full_events", spool_full_events}};
}

AgentCore::AgentCore(PassSpool& spool, std::vector<Pass> source, AgentSettings settings, ChunkWriter write)
    : spool_(spool), source_(std::move(source)), settings_(std::move(settings)), write_(std::move(write)) {
  if (settings_.max_chunk_samples == 0) throw std::invalid_argument("AgentCore: max_chunk_samples must be > 0");
}

void AgentCore::on_ack(const fleet::PassAck& a) {
  if (!settings_.vehicle_id.empty() && a.vehicle_id() != settings_.vehicle_id) return;
  std::lock_guard lk(ack_mu_);
  acks_.push_back(a);
}

AgentStatus AgentCore::step(Clock::time_point now, std::size_t matched, const std::function<bool()>& stop) {
  // 1. Verdicts from the solver.
  std::deque<fleet::PassAck> got;
  {
    std::lock_guard lk(ack_mu_);
    got.swap(acks_);
  }
  for (const auto& a : got) {
    if (!spool_.acknowledge(a.pass_id(), a.accepted(), a.reason())) continue;
    sent_.erase(a.pass_id());
    if (a.accepted()) {
      ++acked_;
      spdlog::info("pass {} acked by {}", a.pass_id(), a.solver_id());
    } else {
      ++rejected_;
      spdlog::warn("pass {} rejected by {}: {}", a.pass_id(), a.solver_id(), a.reason());
    }
  }
  // 2. Release source passes into the spool (paced in real time if asked).
  bool full = false;
  while (next_source_ < source_.size() && now >= next_release_) {
    const Pass& p = source_[next_source_];
    const auto added = spool_.add(p, settings_.spool_limit_bytes);
    if (added == PassSpool::AddResult::full) {  // stays in the source until acks make room
      full = true;
      if (!spool_full_) {
        ++spool_full_events_;
        spdlog::warn("spool full ({} bytes limit): pass {} and {} more wait in the source", settings_.spool_limit_bytes,
                     dds_pass_id(p), source_.size() - next_source_ - 1);
      }
      break;
    }
    ++next_source_;
    if (added == PassSpool::AddResult::added) spdlog::info("pass {} spooled ({} samples)", dds_pass_id(p), p.size());
    else spdlog::debug("pass {} already in the spool", dds_pass_id(p));
    if (settings_.realtime)
      next_release_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                static_cast<double>(p.size()) * p.sample_interval_s()));
  }
  spool_full_ = full;
  // 3. (Re)send: a new reader matched -> everything unacked again.
  if (matched > last_matched_) {
    ++epoch_;
    spdlog::info("{} reader(s) of fleet/passes matched", matched);
  }
  last_matched_ = matched;
  if (matched > 0) {
    const auto resend_after = std::chrono::duration<double>(settings_.resend_interval_s);
    for (const auto& id : spool_.pending()) {
      if (stop && stop()) break;
      auto it = sent_.find(id);
      if (it != sent_.end() && it->second.first == epoch_ && now - it->second.second < resend_after) continue;
      const auto pass = spool_.load(id);
      if (!pass) continue;
      bool ok = true;
      for (const auto& chunk : to_dds_chunks(*pass, settings_.agent_id, settings_.max_chunk_samples))
        ok = write_(chunk) && ok;
      if (!ok) {
        spdlog::warn("pass {}: write failed, retrying later", id);
        break;
      }
      spdlog::info("pass {} {} ({} samples)", id, it != sent_.end() ? "resent" : "published", pass->size());
      sent_[id] = {epoch_, now};
      ++published_;
    }
  }
  const auto counts = spool_.counts();
  AgentStatus s;
  s.pending = counts.pending;
  s.accepted_total = counts.accepted;
  s.rejected_total = counts.rejected;
  s.source_remaining = source_.size() - next_source_;
  s.spool_bytes = counts.pending_bytes;
  s.spool_full = spool_full_;
  s.spool_full_events = spool_full_events_;
  s.published = published_;
  s.acked = acked_;
  s.rejected = rejected_;
  return s;
}

}  // namespace roadfleet::services
