// Closure-tree node templates of the ST engine (internal). Every node is specialised at compile
// time on the storage type T (int16_t for INT, float for REAL, ...) and on the evaluation type V
// (bool, int64_t, float, double), so a scan performs no type dispatch and no name lookup.
// Integers are evaluated in int64_t and wrapped to the declared width after every operation.
// Value nodes (loads, stores, operators, conversions) are in expr_nodes.h, statement nodes
// (control flow, calls) in stmt_nodes.h; include this header.
#pragma once

#include "plc_emulator/st/expr_nodes.h"
#include "plc_emulator/st/stmt_nodes.h"
