// Combining the outputs of `eou clearance --shard I/N` (docs/clearance.md §8): read each shard's
// CSV table, check that the shards belong to one run (same header apart from the shard line
// and the per-offset summaries, same columns, shards 1..N of one offset list each once), and
// build the table one unsharded run writes: the common header, every summary and every row in
// shard order. The rows are kept as written (numbers parsed and rewritten with the same
// significant digits give the same text), so the merged CSV is byte-identical to one process.
#pragma once

#include "eou/io/table.hpp"

#include <istream>
#include <string>
#include <vector>

namespace eou::io {

struct ClearanceShardInput {
    std::string name; // file name for messages
    std::istream *in; // the shard's CSV output
};

struct MergedClearance {
    Table table;
    // Some row's status is the policy's "stop" or a threshold below it: the unsharded run
    // would exit 1.
    bool below_stop = false;
};

// InputError naming the file (and line) on a table that is not a clearance shard, a shard
// given twice or missing, or headers that differ.
MergedClearance merge_clearance_shards(const std::vector<ClearanceShardInput> &shards);

} // namespace eou::io
