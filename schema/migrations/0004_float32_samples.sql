-- isopart schema version 4: a sample's insertion radius, position and normal are stored
-- as float32 (each double rounded to the nearest float), the precision the geodesic
-- matrix already has. In shape_samples from now on:
--   insertion_radii  U float32
--   positions        U x 3 float32 (x, y, z per sample)
--   normals          U x 3 float32 (unit vertex normals)
-- No column constraint changes, so the rows are converted in place.
-- isopart_float32(values) is the store's SQL function converting a float64 BLOB.

UPDATE shape_samples
SET insertion_radii = isopart_float32(insertion_radii),
    positions = isopart_float32(positions),
    normals = isopart_float32(normals);
