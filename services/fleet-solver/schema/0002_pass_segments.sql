-- fleet-solver state file, schema version 2: every accepted pass's section segments (the
-- map-matched samples a section solve works on, pipeline/pass_segment.h), so that the
-- solver reads them when it solves a section instead of keeping every pass in memory
-- (docs/decisions.md D21). Header fields as columns; the per-sample arrays as blobs of
-- the host's 8-byte doubles (the file stays on the machine that wrote it; a blob whose
-- size is not n_samples x 8 is refused when read). A file of version 1 gets the rows of its passes
-- on its next start (restore segments the accepted passes without rows).
CREATE TABLE pass_segments(
  section_id TEXT NOT NULL, pass_id TEXT NOT NULL, vehicle_id TEXT NOT NULL, model TEXT NOT NULL,
  dt_s REAL NOT NULL, first_sample INTEGER NOT NULL, forward INTEGER NOT NULL,
  wheelbase_m REAL NOT NULL, max_speed_mps REAL NOT NULL, match_residual_rms_m REAL NOT NULL,
  n_samples INTEGER NOT NULL, accel_mps2 BLOB NOT NULL, pitch_rate_radps BLOB NOT NULL,
  front_chainage_m BLOB NOT NULL,
  PRIMARY KEY(section_id, pass_id));
CREATE INDEX pass_segments_by_pass ON pass_segments(pass_id);
