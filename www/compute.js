// The page's side of the compute worker (worker.js): requests with ids,
// progress messages, cancellation and recovery. A cancelled or crashed worker
// is terminated and replaced by a fresh one, which `restore` brings back to the
// mesh the page shows (the mesh itself lives in the worker and cannot survive
// it); every pending request then rejects, so nothing waits forever.

/** Thrown by requests that a cancel ended. */
export class Cancelled extends Error {
  constructor() {
    super("cancelled");
    this.name = "Cancelled";
  }
}

export class ComputeWorker {
  /**
   * @param {URL} url the worker module
   * @param {{ onBusy(busy: boolean): void, onProgress(text: string): void, onCrash(message: string): void, restore(): Promise<void> }} hooks
   */
  constructor(url, hooks) {
    this.url = url;
    this.hooks = hooks;
    this.pending = new Map();
    this.nextId = 1;
    this.start();
  }

  get busy() {
    return this.pending.size > 0;
  }

  start() {
    this.worker = new Worker(this.url, { type: "module" });
    this.worker.onmessage = ({ data }) => this.receive(data);
    // A failure outside any request's handler (a trap, an out-of-memory
    // abort): the worker's state is unknown, so it is replaced.
    this.worker.onerror = (event) => {
      event.preventDefault?.();
      const message = event.message || "the compute worker stopped";
      this.replace(new Error(`The compute worker failed: ${message}. It was restarted and the mesh reloaded.`));
      this.hooks.onCrash(message);
    };
  }

  receive(data) {
    const request = this.pending.get(data.id);
    if (!request) return;
    if (data.progress) {
      this.hooks.onProgress(data.progress);
      return;
    }
    this.pending.delete(data.id);
    this.hooks.onBusy(this.busy);
    if (data.error) request.reject(new Error(data.error));
    else request.resolve(data);
  }

  /** Sends a request; resolves with the worker's reply, rejects with its error (or `Cancelled`). */
  call(type, args = {}, transfer = []) {
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, type });
      this.hooks.onBusy(true);
      this.worker.postMessage({ id, type, ...args }, transfer);
    });
  }

  /** Stops whatever runs: the worker is replaced and its pending requests reject with `Cancelled`. */
  async cancel() {
    if (!this.busy) return;
    await this.replace(new Cancelled());
  }

  /** Terminates the worker, rejects what was pending with `reason`, starts a fresh one and restores the mesh. */
  async replace(reason) {
    this.worker.onerror = null;
    this.worker.onmessage = null;
    this.worker.terminate();
    const pending = [...this.pending.values()];
    this.pending.clear();
    this.start();
    for (const request of pending) request.reject(reason);
    this.hooks.onBusy(false);
    await this.hooks.restore();
  }
}
