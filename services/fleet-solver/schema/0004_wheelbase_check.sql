-- fleet-solver state file, schema version 4: the fleet's wheelbase check
-- (pipeline/fleet_wheelbase.h, docs/decisions.md D37). A segment records whether its
-- wheelbase was given (vehicles.yaml, pipeline config, pass header), which the check never
-- moves; rows of older files count as given. vehicle_wheelbases holds the wheelbases the
-- check set, which later passes and solves place the rear axle with: state 1 corrected
-- from previous_wheelbase_m and awaiting confirmation, 2 confirmed or put back (done).
ALTER TABLE pass_segments ADD COLUMN wheelbase_given INTEGER NOT NULL DEFAULT 1;
CREATE TABLE vehicle_wheelbases (
  vehicle_id TEXT PRIMARY KEY,
  wheelbase_m REAL NOT NULL,
  previous_wheelbase_m REAL NOT NULL,
  state INTEGER NOT NULL,
  updated_unix_ns INTEGER NOT NULL
);
