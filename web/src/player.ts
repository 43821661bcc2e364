// The animation of a simulated trajectory: play, pause, scrub, speed; drawn on a canvas.
import type { S } from "./api";
import { drawMotion, prepare, View, type Point } from "./draw";
import { formatReal } from "./numbers";
import { frames, realArray, vector, type Frames } from "./wire";

/** seconds of animation for the whole simulated time at speed 1 */
const DURATION = 8;
const TRAIL_LIMIT = 100;

export class Player {
  private data: Frames | null = null;
  private times: Float64Array = new Float64Array(0);
  private limit: Point[] | null = null;
  private targets: Point[] = [];
  private view = new View();
  private t = 0;
  private speed = 1;
  private playing = false;
  private last = 0;
  private positions = new Float64Array(0);
  /** frames drawn since load (read by the browser test that measures the frame rate) */
  framesDrawn = 0;

  constructor(
    private canvas: HTMLCanvasElement,
    private scrub: HTMLInputElement,
    private out: HTMLElement,
    private button: HTMLElement,
  ) {
    scrub.addEventListener("input", () => {
      this.t = (Number(scrub.value) / 1000) * this.end();
      this.draw();
    });
    button.addEventListener("click", () => (this.playing ? this.pause() : this.play()));
  }

  private end(): number {
    return this.times.length ? this.times[this.times.length - 1] : 0;
  }

  load(tr: S["TrajectoryOut"], targets: Point[]): void {
    this.pause();
    this.data = frames(tr.states);
    this.times = realArray(tr.times);
    const lim = tr.limit ? vector(tr.limit) : null;
    this.limit = lim ? Array.from(lim.re, (x, i) => ({ x, y: lim.im[i] })) : null;
    this.targets = targets;
    this.positions = new Float64Array(2 * this.data.agents);
    // fit: the first and last states, every tenth sample, the limit
    const pts: Point[] = [];
    const { samples, agents, values } = this.data;
    const stride = Math.max(1, Math.floor(samples / 10));
    for (let k = 0; k < samples; k += stride) for (let i = 0; i < agents; i++) pts.push({ x: values[2 * (k * agents + i)], y: values[2 * (k * agents + i) + 1] });
    for (let i = 0; i < agents; i++) pts.push({ x: values[2 * ((samples - 1) * agents + i)], y: values[2 * ((samples - 1) * agents + i) + 1] });
    if (this.limit) pts.push(...this.limit);
    const { w, h } = prepare(this.canvas);
    this.view.fit(pts, w, h, 20);
    this.t = 0;
    this.framesDrawn = 0;
    this.draw();
  }

  clear(): void {
    this.pause();
    this.data = null;
    this.times = new Float64Array(0);
    const { ctx, w, h } = prepare(this.canvas);
    ctx.clearRect(0, 0, w, h);
    ctx.fillStyle = "#4a5560";
    ctx.font = "14px system-ui, sans-serif";
    ctx.fillText("Press “Simulate” to see the agents move.", 12, 24);
    this.scrub.value = "0";
    this.out.textContent = "t = 0";
  }

  setSpeed(s: number): void {
    this.speed = s;
  }

  play(): void {
    if (!this.data) return;
    if (this.t >= this.end()) this.t = 0;
    this.playing = true;
    this.button.textContent = "Pause";
    this.button.setAttribute("aria-pressed", "true");
    this.last = performance.now();
    requestAnimationFrame((now) => this.tick(now));
  }

  pause(): void {
    this.playing = false;
    this.button.textContent = "Play";
    this.button.setAttribute("aria-pressed", "false");
  }

  isPlaying(): boolean {
    return this.playing;
  }

  private tick(now: number): void {
    if (!this.playing) return;
    const dt = Math.min(0.1, (now - this.last) / 1000);
    this.last = now;
    this.t = Math.min(this.end(), this.t + (dt * this.speed * this.end()) / DURATION);
    this.draw();
    if (this.t >= this.end()) { this.pause(); return; }
    requestAnimationFrame((n) => this.tick(n));
  }

  /** Draws the state at the current time (linear between samples). */
  draw(): void {
    const d = this.data;
    if (!d) return;
    const T = this.times;
    let k = 0;
    // binary search of the sample interval
    let lo = 0, hi = T.length - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (T[mid] <= this.t) lo = mid; else hi = mid; }
    k = lo;
    const k1 = Math.min(k + 1, d.samples - 1);
    const span = T[k1] - T[k];
    const u = span > 0 ? Math.min(1, Math.max(0, (this.t - T[k]) / span)) : 0;
    const n2 = 2 * d.agents;
    const a = k * n2, b = k1 * n2, v = d.values, p = this.positions;
    for (let q = 0; q < n2; q++) p[q] = v[a + q] + u * (v[b + q] - v[a + q]);
    let trails: Float64Array[] | null = null;
    if (d.agents <= TRAIL_LIMIT) {
      trails = [];
      for (let i = 0; i < d.agents; i++) {
        const t = new Float64Array(2 * (k + 2));
        for (let s = 0; s <= k; s++) { t[2 * s] = v[s * n2 + 2 * i]; t[2 * s + 1] = v[s * n2 + 2 * i + 1]; }
        t[2 * (k + 1)] = p[2 * i]; t[2 * (k + 1) + 1] = p[2 * i + 1];
        trails.push(t);
      }
    }
    drawMotion(this.canvas, this.view, { targets: this.targets, limit: this.limit, positions: p, trails });
    this.framesDrawn++;
    const end = this.end();
    this.scrub.value = String(end > 0 ? Math.round((1000 * this.t) / end) : 0);
    this.out.textContent = `t = ${formatReal(this.t, 3)}`;
  }
}
