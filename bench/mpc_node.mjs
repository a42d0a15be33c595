// Benchmark: the model predictive law of the static labs (weblab/mpc.js, weblab/qp.js) in Node, one whole run per
// vehicle and design (the book's designs at 0.5 s, from weblab/mpc-fixtures.json), an 8 m step on the nominal
// plant, after one untimed run of the same design. Prints one JSON line per run: the run's time, the QPs solved,
// the solver's iterations per QP, the time per QP and the first, longest and median sample.
// bench/mpc.py calls it (``python bench/mpc.py node``) and sets it beside DAQP's times; alone:
// ``node bench/mpc_node.mjs [T_FINAL [DESIGN ...]]``. ``node bench/mpc_node.mjs lab`` times the MPC lab instead
// (weblab/mpc_lab.js's whole redraw: design, run, plan) at the kernel lab's defaults of each vehicle, the median
// of nine after three untimed redraws (the compiler's tiers settled), with the static labs' configuration of
// weblab/mpc_lab.test.js: wall time, and the process's CPU time (less disturbed by other processes on a loaded
// machine).
import {readFileSync} from "node:fs";
import {modelPredictive} from "../weblab/mpc.js";
import {runLab, simulateSampled, stepReference} from "../weblab/engine.js";
import "../weblab/mpc_lab.js";

const read = name => JSON.parse(readFileSync(new URL(name, import.meta.url), "utf8"));
const fixtures = read("../weblab/mpc-fixtures.json");
if (process.argv[2] === "lab") {
  const base = read("../weblab/fixtures.json").config, lab = fixtures.lab;
  const config = base;
  for (const c of lab.cases.slice(0, 3)) {
    for (let i = 0; i < 3; i++) runLab(config, "mpc", c.values);
    const times = [], cpu = [];
    let qps = 0, iterations = 0;
    for (let i = 0; i < 9; i++) {
      const start = performance.now(), startCpu = process.cpuUsage();
      ({qps, iterations} = runLab(config, "mpc", c.values));
      const used = process.cpuUsage(startCpu);
      times.push(performance.now() - start);
      cpu.push((used.user + used.system) / 1000);
    }
    times.sort((a, b) => a - b);
    cpu.sort((a, b) => a - b);
    console.log(JSON.stringify({lab: "mpc", vehicle: c.values.vehicle, sample_time: c.values.sample_time,
      holds: c.holds, qps, iterations, median_ms: times[4], min_ms: times[0], cpu_median_ms: cpu[4]}));
  }
  process.exit(0);
}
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
    qps: controller.stats.qps, iterations_per_qp: controller.stats.iterations / controller.stats.qps,
    ms_per_qp: ms / controller.stats.qps, first_sample_ms: samples[0],
    longest_sample_ms: sorted[sorted.length - 1], median_sample_ms: sorted[sorted.length >> 1]}));
}
