-- isopart schema version 1: one row per stored shape in `shapes` (small: what a ranking
-- scan reads, including the extremity block), its sample sequence in `shape_samples`
-- (large: read only for the shapes a query refines).
--
-- BLOB layouts (see schema/blob_codec.hpp): packed arrays, little-endian, no header;
-- matrices row-major. int32 = two's complement 32-bit, float64 = IEEE-754 binary64,
-- float32 = IEEE-754 binary32 (the double in memory rounded to nearest).
--
-- Columns marked float64 hold doubles bound as REAL values but have no declared type:
-- with REAL affinity SQLite stores an integral double as an integer, which turns -0.0
-- into 0; without it every double reads back bit-exact.

PRAGMA application_id = 1230196560;  -- 0x4953_4F50, 'ISOP'

CREATE TABLE shapes (
  shape_id            INTEGER PRIMARY KEY,
  name                TEXT NOT NULL UNIQUE,
  label               TEXT,              -- class label; NULL when none was given
  source_path         TEXT NOT NULL,     -- absolute path of the file that was indexed
  content_hash        TEXT NOT NULL,     -- 'fnv1a64:' + 16 hex digits over the file bytes
  file_size           INTEGER NOT NULL,  -- bytes of that file
  vertex_count        INTEGER NOT NULL,  -- of the cleaned mesh (largest component)
  face_count          INTEGER NOT NULL,
  area                NOT NULL,          -- float64
  max_geodesic        NOT NULL,          -- float64: largest geodesic distance seen while sampling
  bbox_min_x          NOT NULL,          -- float64
  bbox_min_y          NOT NULL,          -- float64
  bbox_min_z          NOT NULL,          -- float64
  bbox_max_x          NOT NULL,          -- float64
  bbox_max_y          NOT NULL,          -- float64
  bbox_max_z          NOT NULL,          -- float64
  -- What produced the record: DescriptorParams and the descriptor algorithm version.
  geodesic_backend    TEXT NOT NULL,     -- 'heat' | 'dijkstra'
  base_vertices       INTEGER NOT NULL,
  max_samples         INTEGER NOT NULL,
  dense_radius_factor NOT NULL,          -- float64
  sampling_margin     NOT NULL,          -- float64
  algorithm_version   INTEGER NOT NULL,
  sample_count        INTEGER NOT NULL,  -- U, length of the farthest-point sequence
  extremity_count     INTEGER NOT NULL,  -- E = min(U, 16)
  -- E x E float32, row-major: the top-left block of the U x U geodesic matrix.
  extremity_geodesics BLOB NOT NULL
    CHECK (length(extremity_geodesics) = 4 * extremity_count * extremity_count),
  indexed_at          TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  CHECK (extremity_count <= sample_count)
);

CREATE TABLE shape_samples (
  shape_id        INTEGER PRIMARY KEY REFERENCES shapes (shape_id) ON DELETE CASCADE,
  vertex_ids      BLOB NOT NULL,  -- U int32: internal (cleaned-mesh) vertex ids
  file_vertex_ids BLOB NOT NULL,  -- U int32: vertex numbers in the source file
  insertion_radii BLOB NOT NULL,  -- U float64
  positions       BLOB NOT NULL,  -- U x 3 float64 (x, y, z per sample)
  normals         BLOB NOT NULL,  -- U x 3 float64 (unit vertex normals)
  geodesics       BLOB NOT NULL   -- U x U float32, row-major; last, being the largest
);
