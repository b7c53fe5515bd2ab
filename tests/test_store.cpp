// The shape store: bit-exact round trip of a record, the extremity block, replace by
// name, removal, statistics, refusal of invalid records and of files that are not
// isopart databases.
#include <catch2/catch.hpp>

#include <algorithm>
#include <limits>

#include "blob_codec.hpp"
#include "shape_descriptor.hpp"
#include "store.hpp"
#include "test_indexer_support.hpp"

using namespace isopart;
using isopart_test::same_bits;
using isopart_test::TempDir;

namespace {

StoredShape real_shape(const std::string& name, const Eigen::Vector3d& stretch = {1.3, 1, 0.7}) {
  StoredShape shape;
  shape.name = name;
  shape.label = "ball";
  shape.source_path = "/data/balls/" + name + ".off";
  shape.content_hash = "fnv1a64:0123456789abcdef";
  shape.file_size = 123456;
  shape.descriptor =
      describe_shape(isopart_test::stretched(isopart::icosphere(2), stretch), DescriptorParams{});
  return shape;
}

// A descriptor with awkward values: signed zeros, subnormals, infinities, values that
// are not floats, non-default parameters.
StoredShape awkward_shape() {
  StoredShape shape;
  shape.name = "awkward \"name\" with ünïcode/and/slashes";
  shape.label = "";
  shape.source_path = "relative/path with spaces.ply";
  shape.content_hash = "fnv1a64:ffffffffffffffff";
  shape.file_size = std::numeric_limits<std::int64_t>::max();
  ShapeDescriptor& d = shape.descriptor;
  d.vertex_count = 2147483647;
  d.face_count = 1;
  d.area = 0.1;
  d.bounding_box = {-0.0, std::numeric_limits<double>::denorm_min(), -1e300, 0.0, 1e-310, 1e300};
  d.params.backend = GeodesicBackend::dijkstra;
  d.params.base_vertices = 7;
  d.params.max_samples = 21;
  d.params.dense_radius_factor = 0.1 + 0.2;
  d.params.sampling_margin = 1.0 / 3.0;
  d.algorithm_version = 42;
  const int u = 21;
  d.samples.geodesics = Eigen::MatrixXd::Zero(u, u);
  for (int i = 0; i < u; ++i) {
    d.samples.vertices.push_back(i * 1000003 % 2147483647);
    d.sample_file_vertex_ids.push_back(i == 0 ? -1 : i * 7);
    d.samples.insertion_radii.push_back(i == 0 ? std::numeric_limits<double>::infinity()
                                               : 1.0 / (i + 0.3));
    d.sample_positions.emplace_back(-0.0, i * 0.1, std::numeric_limits<double>::denorm_min());
    d.sample_normals.emplace_back(std::nan(""), -1e-320, 1.0 / 7.0);
    for (int j = 0; j < u; ++j)  // symmetric with a zero diagonal, as geodesics are
      d.samples.geodesics(i, j) = i == j ? 0.0 : 1.0 / (1 + i + j + 0.3 * std::min(i, j));
  }
  d.samples.max_geodesic = 1.0 / 1.3;
  return shape;
}

// The record as the store keeps it.
StoredShape as_stored(StoredShape shape) {
  shape.descriptor = isopart_test::at_store_precision(std::move(shape.descriptor));
  return shape;
}

// Every field, bit-exact.
void require_same_record(const StoredShape& a, const StoredShape& b) {
  CHECK(a.name == b.name);
  CHECK(a.label == b.label);
  CHECK(a.source_path == b.source_path);
  CHECK(a.content_hash == b.content_hash);
  CHECK(a.file_size == b.file_size);
  const ShapeDescriptor& x = a.descriptor;
  const ShapeDescriptor& y = b.descriptor;
  CHECK(x.vertex_count == y.vertex_count);
  CHECK(x.face_count == y.face_count);
  CHECK(same_bits(x.area, y.area));
  for (int k = 0; k < 6; ++k) CHECK(same_bits(x.bounding_box[k], y.bounding_box[k]));
  CHECK(x.samples.vertices == y.samples.vertices);
  CHECK(same_bits(x.samples.insertion_radii, y.samples.insertion_radii));
  CHECK(same_bits(x.samples.max_geodesic, y.samples.max_geodesic));
  CHECK(same_bits(x.samples.geodesics, y.samples.geodesics));
  CHECK(x.sample_file_vertex_ids == y.sample_file_vertex_ids);
  CHECK(same_bits(x.sample_positions, y.sample_positions));
  CHECK(same_bits(x.sample_normals, y.sample_normals));
  CHECK(same_bits(x.surface.positions, y.surface.positions));
  CHECK(same_bits(x.surface.normals, y.surface.normals));
  CHECK(x.params.backend == y.params.backend);
  CHECK(x.params.base_vertices == y.params.base_vertices);
  CHECK(x.params.max_samples == y.params.max_samples);
  CHECK(same_bits(x.params.dense_radius_factor, y.params.dense_radius_factor));
  CHECK(same_bits(x.params.sampling_margin, y.params.sampling_margin));
  CHECK(x.algorithm_version == y.algorithm_version);
}

}  // namespace

TEST_CASE("store: a record round-trips bit-exactly, matrix, radii, positions, normals as float32",
          "[store]") {
  TempDir dir;
  const std::string path = dir / "shapes.db";
  for (const StoredShape& original : {real_shape("ball"), awkward_shape()}) {
    INFO(original.name);
    {
      Store store = Store::open(path);
      store.put(original);
    }
    Store store = Store::open(path);  // reopened: nothing cached
    const std::optional<StoredShape> first = store.get(original.name);
    REQUIRE(first);
    CHECK(first->descriptor.surface.size() == original.descriptor.surface.size());
    // Everything bit-exact except the matrix, the radii, positions and normals, which are
    // the float casts of the doubles.
    require_same_record(as_stored(original), *first);
    // Written again and read again: identical.
    store.put(*first);
    const std::optional<StoredShape> second = store.get(original.name);
    REQUIRE(second);
    require_same_record(*first, *second);
    CHECK(store.integrity_check() == "ok");
  }
}

TEST_CASE("store: for_each_shape reads the same records as get, in name order", "[store]") {
  TempDir dir;
  Store store = Store::open(dir / "shapes.db");
  const std::vector<StoredShape> shapes = {real_shape("b", {1, 1, 1}), real_shape("a"),
                                           awkward_shape()};
  store.put_batch(shapes);
  std::vector<std::string> names;
  store.for_each_shape([&](const StoredShape& shape) {
    names.push_back(shape.name);
    const std::optional<StoredShape> direct = store.get(shape.name);
    REQUIRE(direct);
    require_same_record(*direct, shape);
  });
  CHECK(names == std::vector<std::string>{"a", "awkward \"name\" with ünïcode/and/slashes", "b"});
}

TEST_CASE("store: the extremity block is the top-left of the stored matrix", "[store]") {
  TempDir dir;
  Store store = Store::open(dir / "shapes.db");
  const StoredShape shape = real_shape("ball");
  const int u = shape.descriptor.samples.size();
  REQUIRE(u > 24);
  store.put(shape);
  const Eigen::MatrixXd stored = store.get("ball")->descriptor.samples.geodesics;
  for (int n : {1, 5, 10, stored_extremity_count, 20, u, u + 100}) {
    INFO("n = " << n);
    const std::optional<ExtremityBlock> block = store.extremities("ball", n);
    REQUIRE(block);
    const int expected = std::min(n, u);
    CHECK(same_bits(block->geodesics, Eigen::MatrixXd(stored.topLeftCorner(expected, expected))));
    CHECK(block->sample_count == u);
    CHECK(block->vertex_count == shape.descriptor.vertex_count);
    CHECK(same_bits(block->area, shape.descriptor.area));
    CHECK(same_bits(block->max_geodesic, shape.descriptor.samples.max_geodesic));
    CHECK(block->label == "ball");
  }
  CHECK_FALSE(store.extremities("no such shape", 10));

  store.put(real_shape("another", {1, 1.5, 1}));
  std::vector<std::string> scanned;
  store.scan_extremities(10, [&](const ExtremityBlock& block) {
    scanned.push_back(block.name);
    CHECK(block.geodesics.rows() == 10);
  });
  CHECK(scanned == std::vector<std::string>{"another", "ball"});
}

TEST_CASE("store: put replaces by name, remove deletes the samples too", "[store]") {
  TempDir dir;
  Store store = Store::open(dir / "shapes.db");
  StoredShape first = real_shape("x", {1, 1, 1});
  StoredShape second = real_shape("x", {2, 1, 1});
  second.label = "changed";
  store.put(first);
  store.put(second);
  CHECK(store.shape_count() == 1);
  const std::optional<StoredShape> read = store.get("x");
  REQUIRE(read);
  CHECK(read->label == "changed");
  CHECK(same_bits(read->descriptor.area, second.descriptor.area));
  const int u = second.descriptor.samples.size();
  StoreStats stats = store.stats();
  CHECK(stats.shapes == 1);
  // The first record's samples are gone; one float32 triangle remains.
  CHECK(stats.geodesic_bytes == 2LL * u * (u - 1));
  CHECK(stats.samples == u);
  CHECK(stats.journal_mode == "wal");
  CHECK(stats.schema_version == latest_schema_version());
  REQUIRE(stats.labels.size() == 1);
  CHECK(stats.labels[0].label == "changed");
  REQUIRE(stats.parameter_sets.size() == 1);
  CHECK(stats.parameter_sets[0].shapes == 1);

  const std::vector<std::string> names = {"x", "not there"};
  CHECK(store.remove(names) == std::vector<std::string>{"not there"});
  CHECK(store.shape_count() == 0);
  stats = store.stats();
  CHECK(stats.geodesic_bytes == 0);
  CHECK(stats.sample_bytes == 0);
  CHECK(store.integrity_check() == "ok");
}

TEST_CASE("store: an inconsistent record is refused and its batch not written", "[store]") {
  TempDir dir;
  Store store = Store::open(dir / "shapes.db");
  StoredShape bad = real_shape("bad");
  bad.descriptor.sample_normals.pop_back();
  const std::vector<StoredShape> batch = {real_shape("good"), bad};
  CHECK_THROWS_AS(store.put_batch(batch), StoreError);
  CHECK_THROWS_WITH(store.put(bad), Catch::Contains("normals"));
  StoredShape unnamed = real_shape("");
  CHECK_THROWS_AS(store.put(unnamed), StoreError);
  CHECK(store.shape_count() == 0);
}

TEST_CASE("store: metadata updates change label and path only", "[store]") {
  TempDir dir;
  Store store = Store::open(dir / "shapes.db");
  const StoredShape shape = real_shape("ball");
  store.put(shape);
  ShapeMetadataUpdate update;
  update.name = "ball";
  update.label = "sphere";
  update.source_path = "/moved/ball.off";
  store.put_batch({}, std::span(&update, 1));
  StoredShape read = *store.get("ball");
  CHECK(read.label == "sphere");
  CHECK(read.source_path == "/moved/ball.off");
  update.label.reset();  // keep the label
  update.source_path = "/again/ball.off";
  store.put_batch({}, std::span(&update, 1));
  read = *store.get("ball");
  CHECK(read.label == "sphere");
  CHECK(read.source_path == "/again/ball.off");
  read.label = shape.label;
  read.source_path = shape.source_path;
  require_same_record(as_stored(shape), read);
}

TEST_CASE("store: missing files and foreign files are refused clearly", "[store]") {
  TempDir dir;
  StoreOptions existing;
  existing.create_if_missing = false;
  CHECK_THROWS_WITH(Store::open(dir / "missing.db", existing), Catch::Contains("no such database"));
  CHECK_FALSE(std::filesystem::exists(dir / "missing.db"));
  // A database in a missing folder: that folder named, not the private file made first.
  CHECK_THROWS_WITH(Store::open(dir / "no/such/folder/shapes.db"),
                    dir / "no/such/folder/shapes.db" + ": cannot create database: folder " +
                        (dir / "no/such/folder") + " does not exist");

  isopart_test::write_text(dir / "text.db", std::string(4096, 'x'));
  CHECK_THROWS_WITH(Store::open(dir / "text.db"), Catch::Contains("not an isopart database"));
}

TEST_CASE("store: BLOB codecs are little-endian and check their sizes", "[store]") {
  const std::vector<int> ids = {1, -2};
  const Bytes int_bytes = encode_int32(ids);
  REQUIRE(int_bytes.size() == 8);
  CHECK(std::to_integer<int>(int_bytes[0]) == 1);
  CHECK(std::to_integer<int>(int_bytes[4]) == 0xfe);
  CHECK(std::to_integer<int>(int_bytes[7]) == 0xff);
  CHECK(decode_int32(int_bytes, 2, "ids") == ids);
  CHECK_THROWS_AS(decode_int32(int_bytes, 3, "ids"), StoreError);

  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  const Bytes matrix_bytes = encode_float32_matrix(m);
  REQUIRE(matrix_bytes.size() == 24);
  // Row-major: the second float is m(0, 1) = 2.0f = 0x40000000.
  CHECK(std::to_integer<int>(matrix_bytes[7]) == 0x40);
  CHECK(decode_float32_matrix(matrix_bytes, 2, 3, "m") == m);
  CHECK(decode_float32_block(matrix_bytes, 2, 3, 2, "m") == m.leftCols(2));
  CHECK_THROWS_AS(decode_float32_matrix(matrix_bytes, 3, 3, "m"), StoreError);
}
