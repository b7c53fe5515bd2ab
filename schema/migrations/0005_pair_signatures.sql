-- isopart schema version 5: each shape's pair signature (engine/pair_signature.hpp), the
-- distribution of scale-free features of its sample pairs, by which stage 1 picks the
-- shapes stage 2 verifies. In shapes from now on:
--   pair_signature  S float32 summing to 1 (S = 1008 bins); computed from the shape's
--                   samples (positions, normals, geodesics), NULL only where they cannot
--                   be read
-- isopart_pair_signature(positions, normals, geodesics, U) is the store's SQL function
-- computing it from a version-4 sample row.

ALTER TABLE shapes ADD COLUMN pair_signature BLOB;

UPDATE shapes
SET pair_signature = (SELECT isopart_pair_signature(p.positions, p.normals, p.geodesics,
                                                    shapes.sample_count)
                      FROM shape_samples p WHERE p.shape_id = shapes.shape_id);
