// The raw-content zstd dictionary of compressed METADATA sections ("hjt-metadata-1",
// docs/format.md): a typical METADATA text of `hjtab compress` (the unicycle example, 3
// situations), so that a file's keys and common strings cost a few bytes each. Frozen: every
// file with a zstd METADATA section is decoded with these exact bytes (their XXH64 is checked
// by tests/formats/metadata_zstd_test.cpp); a new dictionary needs a new codec.
#pragma once
#include <string_view>

namespace hjtab::formats::detail {

inline constexpr std::string_view kMetadataDictionary = R"hjtdict({
 "compression": {
  "situations": [
   {
    "bytes": 1429,
    "codec": "tiled",
    "measured_max_error": 0.010000676083576021,
    "parameters": {
     "coarse_bytes": 360,
     "layout": "layered",
     "prior": false,
     "step": 0.02001341436571574,
     "tile": [
      8,
      8,
      16
     ],
     "wrap_axes": 4
    },
    "raw_bytes": 29568,
    "relative": true,
    "situation": 0,
    "tol_argument": 0.001,
    "tolerance": 0.010006707192864577,
    "value_range": [
     0.0,
     10.006707192864576
    ]
   },
   {
    "bytes": 1453,
    "codec": "tiled",
    "measured_max_error": 0.009772566818928574,
    "parameters": {
     "coarse_bytes": 373,
     "layout": "layered",
     "prior": true,
     "step": 0.019545133637858748,
     "tile": [
      8,
      8,
      16
     ],
     "wrap_axes": 4
    },
    "raw_bytes": 29568,
    "relative": true,
    "situation": 1,
    "tol_argument": 0.001,
    "tolerance": 0.00977256682870194,
    "value_range": [
     0.0,
     9.77256682870194
    ]
   },
   {
    "bytes": 1436,
    "codec": "tiled",
    "measured_max_error": 0.010005556154081496,
    "parameters": {
     "coarse_bytes": 362,
     "layout": "layered",
     "prior": false,
     "step": 0.02001341436571574,
     "tile": [
      8,
      8,
      16
     ],
     "wrap_axes": 4
    },
    "raw_bytes": 29568,
    "relative": true,
    "situation": 2,
    "tol_argument": 0.001,
    "tolerance": 0.010006707192864577,
    "value_range": [
     0.0,
     10.006707192864576
    ]
   }
  ],
  "verified": "max |V - V'| measured over every node after decoding"
 },
 "format": {
  "major": 1,
  "minor": 0,
  "name": "hjt"
 },
 "grid": {
  "axes": [
   {
    "hi": 4.0,
    "lo": 0.0,
    "n": 11,
    "name": "x",
    "periodic": false,
    "spacing": 0.4,
    "unit": "m"
   },
   {
    "hi": 10.0,
    "lo": 0.0,
    "n": 21,
    "name": "y",
    "periodic": false,
    "spacing": 0.5,
    "unit": "m"
   },
   {
    "hi": 3.141592653589793,
    "lo": -3.141592653589793,
    "n": 16,
    "name": "psi",
    "periodic": true,
    "spacing": 0.39269908169872414,
    "unit": "rad"
   }
  ],
  "outside_slope": 0.7071067811865475
 },
 "metadata": {
  "model": {
   "name": "unicycle",
   "vmax": 1.0,
   "vmin": 0.0,
   "wmax": 1.0
  },
  "problem": {
   "kind": "minimum_time",
   "store": "time",
   "target": {
    "center": [
     2.0,
     8.0
    ],
    "radius": 0.3
   }
  },
  "situations": 3,
  "solver": "semi_lagrangian",
  "solver_options": {
   "controls": [
    3,
    9
   ],
   "foot": "euler",
   "scheme": "policy_iteration",
   "tolerance": 1e-06
  },
  "source": "examples/unicycle_target.toml",
  "sweep": [
   {
    "key": "problem.target.center[0]",
    "name": "target_x",
    "values": [
     1.0,
     2.0,
     3.0
    ]
   }
  ],
  "threads": 2,
  "title": "unicycle: minimum time to a disk"
 },
 "parameter_names": [
  "target_x"
 ],
 "provenance": {
  "command": "hjtab compress table.hjt -o table-tiled.hjt --tol 1e-3 --relative",
  "created": "2026-12-19T00:00:00Z",
  "library": "hjtab",
  "version": "0.1.0"
 },
 "situations": [
  {
   "index": 0,
   "metadata": {
    "controls": 27,
    "dt": 0.2776801836348979,
    "foot": "euler",
    "iterations": 14,
    "linear_solvers": [
     "umfpack",
     "umfpack",
     "umfpack"
    ],
    "linear_solves": 3,
    "lipschitz_bound": 1.0,
    "model": "unicycle",
    "node_control_updates": 1384992.0,
    "nodes": 3696,
    "outside_slope": 0.7071067811865475,
    "parameters": {
     "target_x": 1.0
    },
    "residuals": [
     0.6844373634200883,
     0.4684545044454418,
     0.23380193173032227,
     0.1501995211884296,
     0.0751169771235588,
     0.03108782684599687,
     0.007253098763949639,
     0.004993050480034844,
     0.005780446486182367,
     0.0007536849910189103,
     0.00014350764981396757,
     5.02048210460071e-06,
     1.557168153532018e-06,
     7.216449660063518e-16
    ],
    "scheme": "policy_iteration",
    "se2_invariant": true,
    "shape": [
     11,
     21,
     16
    ],
    "solver": "semi_lagrangian",
    "spec_hash": "9165931803869796802",
    "speed_bound": 1.4142135623730951,
    "store": "time",
    "sweeps": "gauss_seidel",
    "termination": "converged",
    "time_cap": 1000.0,
    "values": "minimum time T [s]",
    "wall_seconds": 0.712014329
   },
   "parameters": {
    "target_x": 1.0
   }
  },
  {
   "index": 1,
   "metadata": {
    "controls": 27,
    "dt": 0.2776801836348979,
    "foot": "euler",
    "iterations": 13,
    "linear_solvers": [
     "umfpack",
     "umfpack"
    ],
    "linear_solves": 2,
    "lipschitz_bound": 1.0,
    "model": "unicycle",
    "node_control_updates": 1291680.0,
    "nodes": 3696,
    "outside_slope": 0.7071067811865475,
    "parameters": {
     "target_x": 2.0
    },
    "residuals": [
     0.6844373634200883,
     0.4684545044454418,
     0.2553105902947176,
     0.07538102993476536,
     0.07361472220087506,
     0.030036577404187415,
     0.004897977922107333,
     0.002619055077304422,
     0.0030586688561496933,
     0.0011142651481833576,
     0.0001976891473407516,
     2.531768278646318e-05,
     7.216449660063518e-16
    ],
    "scheme": "policy_iteration",
    "se2_invariant": true,
    "shape": [
     11,
     21,
     16
    ],
    "solver": "semi_lagrangian",
    "spec_hash": "7338394426656304613",
    "speed_bound": 1.4142135623730951,
    "store": "time",
    "sweeps": "gauss_seidel",
    "termination": "converged",
    "time_cap": 1000.0,
    "values": "minimum time T [s]",
    "wall_seconds": 0.627737422
   },
   "parameters": {
    "target_x": 2.0
   }
  },
  {
   "index": 2,
   "metadata": {
    "controls": 27,
    "dt": 0.2776801836348979,
    "foot": "euler",
    "iterations": 13,
    "linear_solvers": [
     "umfpack",
     "umfpack"
    ],
    "linear_solves": 2,
    "lipschitz_bound": 1.0,
    "model": "unicycle",
    "node_control_updates": 1286064.0,
    "nodes": 3696,
    "outside_slope": 0.7071067811865475,
    "parameters": {
     "target_x": 3.0
    },
    "residuals": [
     0.6844373634200883,
     0.4684545044454418,
     0.2553105902947176,
     0.15019952118842983,
     0.0773561630084284,
     0.02966511897656343,
     0.012380760695840931,
     0.006374852978215051,
     0.006704492546032337,
     0.003512241326916188,
     0.00029153596596320774,
     2.7046792193674563e-05,
     3.882723254022835e-07
    ],
    "scheme": "policy_iteration",
    "se2_invariant": true,
    "shape": [
     11,
     21,
     16
    ],
    "solver": "semi_lagrangian",
    "spec_hash": "432008237569050512",
    "speed_bound": 1.4142135623730951,
    "store": "time",
    "sweeps": "gauss_seidel",
    "termination": "converged",
    "time_cap": 1000.0,
    "values": "minimum time T [s]",
    "wall_seconds": 0.360214299
   },
   "parameters": {
    "target_x": 3.0
   }
  }
 ],
 "value_type": "float64"
})hjtdict";

}  // namespace hjtab::formats::detail
