-- fleet-solver state file, schema version 3: an accepted pass is acked once it is
-- committed, before it is map matched (docs/decisions.md, "Fast path" entry). Its row then
-- holds the binary body (pass_body.h: CDR of the fleet::Pass) instead of the fleet-pass/1
-- text (csv stays for the rows of older files); its segments follow in a second
-- transaction. A restart segments the accepted passes that have neither segments nor
-- no_sections = 1 (matched after the ack, covering no section of the network).
ALTER TABLE passes ADD COLUMN body BLOB;
ALTER TABLE passes ADD COLUMN no_sections INTEGER NOT NULL DEFAULT 0;
