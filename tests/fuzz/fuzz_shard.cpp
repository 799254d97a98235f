// A shard file as ppm-place merge reads it: the FeatureCollection split
// line by line (io::split_feature_collection), the shard record of its
// generator (ppm/shard.h), and the merge of it alone, with the counts,
// ranges and allocation limits checked before anything is trusted.
#include "fuzz.h"
#include "ppm/shard.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  return fuzz::run([&] {
    ppm::ShardFile shard;
    shard.path = "shard.geojson";
    shard.text = io::split_feature_collection(std::string(fuzz::text(data, size)), shard.path);
    shard.record = ppm::ShardRecord::from_json(shard.text.generator, shard.path, "ppm-place");
    std::vector<ppm::ShardFile> shards;
    shards.push_back(std::move(shard));
    ppm::merge_shards(shards, "plants.geojson");
  });
}
