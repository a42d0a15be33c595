// The numerics of the book's static labs, in one import: plant, thrust law, designs, simulation, metrics. No DOM.
//
// A port of rovlib (vehicles -> designs -> law -> simulate -> step_metrics -> Specification.violations) for
// the reader's browser, one module per concept of rovlib. Every number that is data (vehicles, slider ranges and
// defaults, the run-length rule, the specification, the output grid) comes from the configuration rovlib writes
// (rovlib/labs/web.py); the modules hold only the formulas. The Node tests (engine.test.js and the labs' tests)
// import them from here and check them against traces and metrics that rovlib writes (make_fixtures.py).
//
// This file only re-exports, for Node: book/_ext/weblab.py bundles the modules themselves (its SOURCES), not this
// file, into the classic script the book serves.

export * from "./laws.js";
export * from "./designs.js";
export * from "./optimal.js";
export * from "./twodof.js";
export * from "./references.js";
export * from "./parts.js";
export * from "./simulation.js";
export * from "./metrics.js";
export * from "./specification.js";
export * from "./cycles.js";
export * from "./smc.js";
export * from "./labs.js";
export * from "./open_loop.js";
export * from "./comparison.js";
