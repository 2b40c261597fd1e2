#pragma once
// The stored form of an accepted pass (state DB schema 3, passes.body): the complete
// fleet::Pass as received, CDR encoded (Fast CDR, with its encapsulation header, so the
// byte order travels with it), agent_id cleared. Encoding is a copy of the arrays, unlike
// the fleet-pass/1 text older files keep (~50 ms and 3.5x the bytes per 50-s pass), so
// the ack waits for little more than the commit (docs/decisions.md, "Fast path" entry).
// Two passes with the same content encode to the same bytes whichever agent instance sent
// them and however they were chunked: a resend is recognised by comparing bodies.
#include <string>
#include <string_view>

#include "roadfleet.h"

namespace roadfleet::services {

/// `complete` (chunk_count 1, as PassReassembler returns it) as the stored body.
std::string encode_pass_body(const fleet::Pass& complete);
/// A stored body back; throws std::runtime_error if it is not one.
fleet::Pass decode_pass_body(std::string_view body);

}  // namespace roadfleet::services
