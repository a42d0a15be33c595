// Benchmark: the model predictive law of the static labs (weblab/mpc.js, weblab/qp.js) in Node, one whole run per
// vehicle and design (the book's designs at 0.5 s, from weblab/mpc-fixtures.json), an 8 m step on the nominal
// plant, after one untimed run of the same design. Prints one JSON line per run: the run's time, the QPs solved,
// the solver's iterations per QP, the time per QP and the first, longest and median sample.
// bench/mpc.py calls it (``python bench/mpc.py node``) and sets it beside DAQP's times; alone:
// ``node bench/mpc_node.mjs [T_FINAL [DESIGN ...]]``.
import {readFileSync} from "node:fs";
import {modelPredictive} from "../weblab/mpc.js";
import {simulateSampled, stepReference} from "../weblab/engine.js";

const fixtures = JSON.parse(readFileSync(new URL("../weblab/mpc-fixtures.json", import.meta.url), "utf8"));
const tFinal = Number(process.argv[2] || 60);
const all = ["SIRI-nominal", "SIRI-robust", "RRC-nominal", "RRC-robust", "NEROV-nominal", "NEROV-robust"];
for (const key of process.argv.length > 3 ? process.argv.slice(3) : all) {
  const design = fixtures.designs[key];
  // one untimed run first: a page runs the law at every redraw, so what it waits for is the compiled code's time
  simulateSampled(design.model, modelPredictive(design).law, stepReference(8), tFinal, design.sample_time);
  const controller = modelPredictive(design);
  // the longest sample: time each command
  const law = controller.law, samples = [];
  const timed = {
    thrustCommand: (...a) => {
      const s = performance.now(), u = law.thrustCommand(...a);
      samples.push(performance.now() - s);
      return u;
    },
    integralRate: law.integralRate,
  };
  const start = performance.now();
  simulateSampled(design.model, timed, stepReference(8), tFinal, design.sample_time);
  const ms = performance.now() - start;
  const sorted = [...samples].sort((a, b) => a - b);
  console.log(JSON.stringify({design: key, horizon: design.horizon, t_final: tFinal, run_ms: ms,
    qps: controller.stats.qps, iterations_per_qp: controller.stats.iterations / controller.stats.qps, ms_per_qp: ms / controller.stats.qps, first_sample_ms: samples[0],
    longest_sample_ms: sorted[sorted.length - 1], median_sample_ms: sorted[sorted.length >> 1]}));
}
