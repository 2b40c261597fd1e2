#include "roadfleet/services/query_protocol.h"

#include <ostream>

namespace roadfleet::services {

std::string_view to_string(QueryStatus status) {
  switch (status) {
    case QueryStatus::kOk: return "ok";
    case QueryStatus::kBadRequest: return "bad request";
    case QueryStatus::kNotFound: return "not found";
    case QueryStatus::kInternalError: return "internal error";
  }
  return "unknown status";
}

std::ostream& operator<<(std::ostream& os, QueryStatus status) {
  return os << static_cast<std::int32_t>(status) << " (" << to_string(status) << ")";
}

QueryResponder responder_of(std::string_view kind) {
  return kind == query_kind::kResolve ? QueryResponder::kFleetSolver : QueryResponder::kProfileStore;
}

fleet::Query make_query(std::string client_id, std::string correlation_id, std::string_view kind,
                        const std::vector<std::pair<std::string, std::string>>& arguments) {
  fleet::Query q;
  q.correlation_id(std::move(correlation_id));
  q.client_id(std::move(client_id));
  q.kind(std::string(kind));
  std::vector<fleet::Argument> args;
  args.reserve(arguments.size());
  for (const auto& [name, value] : arguments) {
    fleet::Argument a;
    a.name(name);
    a.value(value);
    args.push_back(std::move(a));
  }
  q.arguments(std::move(args));
  return q;
}

std::optional<std::string> argument(const fleet::Query& query, std::string_view name) {
  for (const auto& a : query.arguments())
    if (a.name() == name) return a.value();
  return std::nullopt;
}

fleet::QueryReply make_reply(const fleet::Query& query, QueryStatus status, std::string error) {
  fleet::QueryReply r;
  r.correlation_id(query.correlation_id());
  r.client_id(query.client_id());
  set_status(r, status);
  r.error(std::move(error));
  return r;
}

void set_status(fleet::QueryReply& reply, QueryStatus status) { reply.status(static_cast<std::int32_t>(status)); }

QueryStatus status_of(const fleet::QueryReply& reply) { return static_cast<QueryStatus>(reply.status()); }

}  // namespace roadfleet::services
