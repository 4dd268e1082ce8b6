// A tiny app against the installed package, built by Vite and by esbuild: it plans paper-tray
// through cartonfold/worker, cancels a long plan (served without COOP/COEP: the worker is
// replaced), plans again, and reports in document.body.dataset.result.
import { CartonfoldWorker, isCartonfoldError } from 'cartonfold/worker';

const worker = new CartonfoldWorker();
const out = { shared: worker.sharedCancel };
try {
  const tray = await worker.preset('paper-tray');
  let progress = 0;
  const plan = await worker.plan(tray, { options: { top: 3 }, onProgress: () => { progress++; }, progressInterval: 0 });
  Object.assign(out, { count: plan.count, first: plan.sequences[0].order.join(' '), progress });
  const long = await worker.preset('hex-box');
  const controller = new AbortController();
  const started = performance.now();
  const pending = worker.plan(long, { options: { top: 1, budget: 1e12, relevance: false }, signal: controller.signal });
  setTimeout(() => controller.abort(), 500);
  try {
    await pending;
    out.cancel = 'finished';
  } catch (e) {
    out.cancel = e.name;
    out.cancelMs = Math.round(performance.now() - started);
  }
  const t0 = performance.now();
  out.again = (await worker.plan(tray, { options: { top: 1 } })).count;
  out.againMs = Math.round(performance.now() - t0);
  // Cancelling a request that waits behind another leaves the running one alone.
  const running = worker.plan(await worker.preset('lidded-tray'), { options: { top: 1 } });
  const waiting = new AbortController();
  const queued = worker.plan(tray, { options: { top: 1 }, signal: waiting.signal }).then(() => 'finished', (e) => e.name);
  waiting.abort();
  out.queued = [(await running).count, await queued];
  out.spawned = worker.spawned;
  try {
    await worker.plan(tray, { options: { top: -1 } });
  } catch (e) {
    out.error = [isCartonfoldError(e), e.code, e.path];
  }
  // Paper-tray's first row runs as a motion with the paper's cell: exported as it is.
  const asPlanned = { check: plan.check, rank: 1, rankBy: plan.rankBy };
  out.exported = await worker.rapid(tray, plan.sequences[0].order, asPlanned).then((t) => t.split('\n')[1], (e) => e.code);
  // The tray's first row does not: refused, then exported as a draft.
  const box = await worker.preset('tray');
  const boxPlan = await worker.plan(box, { options: { top: 1 } });
  const boxPlanned = { check: boxPlan.check, rank: 1, rankBy: boxPlan.rankBy };
  out.refused = await worker.rapid(box, boxPlan.sequences[0].order, boxPlanned).then(() => 'exported', (e) => e.code);
  out.rapid = (await worker.rapid(box, boxPlan.sequences[0].order, { ...boxPlanned, allowUnsafe: true })).split('\n').slice(0, 2).join('\n');
} catch (e) {
  out.failed = `${e.name}: ${e.message}`;
}
document.body.dataset.result = JSON.stringify(out);
