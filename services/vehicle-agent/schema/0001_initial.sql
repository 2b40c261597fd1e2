-- vehicle-agent spool, schema version 1: every pass until the solver's verdict. state is
-- 'pending', 'accepted' or 'rejected'; an acked pass keeps its row without csv (its
-- fleet-pass/1 text), so that replaying the same source after a restart does not send it
-- again.
--
-- IF NOT EXISTS: spools written before the schema was versioned (user_version 0) have
-- this table already and are adopted as version 1.

CREATE TABLE IF NOT EXISTS spool(
  pass_id TEXT PRIMARY KEY, vehicle_id TEXT NOT NULL, state TEXT NOT NULL, reason TEXT NOT NULL DEFAULT '',
  added_unix_ns INTEGER NOT NULL, acked_unix_ns INTEGER, csv BLOB);
