"""
The one job runner: tasks in this process, in joblib (loky) processes, or on a Dask cluster.

A Task is a key and a call fn(**kwargs) that must be a pure function of its arguments (a
spec, data, a seed derived from the task's identity), so its result is the same whichever
worker runs it and however many there are. The runner only decides where tasks run:

- jobs=1: one after the other in this process;
- jobs=N: N loky worker processes through joblib, largest tasks first;
- scheduler='tcp://HOST:PORT': an existing dask.distributed cluster (the tools default it to
  $DASK_SCHEDULER_ADDRESS); its workers must be able to import fhmm_ros, same version.

Progress is drawn with tqdm on stderr (overall, and one bar per running EM fit), and only
when stderr is a terminal: a task whose `steps` is set gets a `progress` callback for its
fit (core fit(callback=...)) that sends (key, EM iteration, log-likelihood) back here.
"""
from dataclasses import dataclass
import math
import multiprocessing
import sys
import threading
import uuid


@dataclass(frozen=True)
class Task:
    """One call fn(**kwargs) under a key; steps > 0: fn takes progress= (EM iterations)."""

    key: tuple
    fn: object
    kwargs: dict
    steps: int = 0
    size: float = 0.0          # a work estimate: large tasks start first


class Ticker:
    """A fit callback that sends (key, iteration, log-likelihood) through a channel."""

    def __init__(self, channel, key):
        self.channel = channel
        self.key = key

    def __call__(self, monitor):
        """Send the monitor's latest iteration."""
        value = monitor.history[-1] if monitor.history else math.nan
        self.channel.put((self.key, monitor.iter, float(value)))


def describe(key):
    """Return a task key as a short text."""
    return ' '.join(str(k) for k in key if k is not None)


class Progress:
    """tqdm bars on stderr: finished tasks, and EM iterations of each running fit."""

    def __init__(self, total, what, enabled=True, stream=None):
        from tqdm import tqdm
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = bool(enabled) and getattr(self.stream, 'isatty', lambda: False)()
        self.lock = threading.Lock()
        self.tqdm = tqdm
        self.overall = tqdm(total=total, desc=what, unit='task', file=self.stream,
                            disable=not self.enabled, dynamic_ncols=True)
        self.bars, self.finished, self.steps = {}, set(), {}

    def tick(self, key, iteration, log_p):
        """Show one EM iteration of the fit of task `key`."""
        with self.lock:
            if not self.enabled or key in self.finished:
                return
            bar = self.bars.get(key)
            if bar is None:
                bar = self.bars[key] = self.tqdm(
                    total=self.steps.get(key) or None, desc=describe(key), unit='it',
                    leave=False, file=self.stream, dynamic_ncols=True)
            bar.update(int(iteration) - bar.n)
            bar.set_postfix_str(f'LL {log_p:.1f}', refresh=True)

    def done(self, key):
        """Count a finished task."""
        with self.lock:
            self.finished.add(key)
            bar = self.bars.pop(key, None)
            if bar is not None:
                bar.close()
            self.overall.set_postfix_str(describe(key), refresh=False)
            self.overall.update(1)

    def close(self):
        """Remove the bars of tasks that never finished; close the overall bar."""
        with self.lock:
            for bar in self.bars.values():
                bar.close()
            self.bars.clear()
            self.overall.close()


class _Direct:
    """A channel for tasks run in this process: ticks go straight to the bars."""

    def __init__(self, progress):
        self.progress = progress

    def put(self, item):
        self.progress.tick(*item)


def _call(key, fn, kwargs, ticker):
    """Run one task in a worker; return (key, result)."""
    if ticker is not None:
        kwargs = {**kwargs, 'progress': ticker}
    return key, fn(**kwargs)


FLUSH = '__fhmm_ros_flush__'     # a marker the runner puts behind a finished task's ticks
FLUSH_TIMEOUT_S = 30.0           # progress is only shown: never wait longer for it


class _Drain:
    """
    A thread moving ticks from a worker channel to the bars, in the order they were put.

    A worker puts its last tick before it returns, so when a task's result is back, flush()
    puts a marker behind its ticks and waits until the thread reaches it: the fit's last
    iteration is drawn before done() closes its bar, however loaded the machine.
    """

    def __init__(self, channel, progress):
        self.channel, self.progress = channel, progress
        self.stop = threading.Event()
        self.cond = threading.Condition()
        self.put = self.reached = 0
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        while True:
            try:
                item = self.channel.get(timeout=0.1)
            except Exception:     # queue.Empty (manager proxy) or a timeout (Dask queue)
                if self.stop.is_set():
                    return
                continue
            if item[0] == FLUSH:
                with self.cond:
                    self.reached = max(self.reached, item[1])
                    self.cond.notify_all()
            else:
                self.progress.tick(*item)

    def flush(self):
        """Wait until every tick put before now is drawn (at most FLUSH_TIMEOUT_S)."""
        self.put += 1
        self.channel.put((FLUSH, self.put))
        with self.cond:
            self.cond.wait_for(lambda: self.reached >= self.put, timeout=FLUSH_TIMEOUT_S)

    def close(self):
        """Stop the thread once the channel is empty."""
        self.stop.set()
        self.thread.join()


class Runner:
    """Where tasks run: jobs=1 here, jobs=N loky processes, scheduler: a Dask cluster."""

    def __init__(self, jobs=1, scheduler=None, progress=True):
        self.jobs = max(1, int(jobs))
        self.scheduler = scheduler or None
        self.progress = bool(progress)
        self.client = None

    @property
    def kind(self):
        """Return 'dask', 'loky' or 'serial'."""
        if self.scheduler:
            return 'dask'
        return 'loky' if self.jobs > 1 else 'serial'

    def __enter__(self):
        """Use the runner in a with block (the Dask client is closed at its end)."""
        return self

    def __exit__(self, *exc):
        """Close the Dask client, if one was opened."""
        self.close()

    def close(self):
        """Close the Dask client, if one was opened."""
        if self.client is not None:
            self.client.close()
            self.client = None

    def dask_client(self):
        """Return the distributed.Client of the scheduler (opened on first use)."""
        if self.client is None:
            from distributed import Client
            self.client = Client(self.scheduler, set_as_default=False)
        return self.client

    def run(self, tasks, what='tasks'):
        """Run every task; return {key: result}. A task's exception is raised here."""
        tasks = list(tasks)
        keys = [t.key for t in tasks]
        if len(set(keys)) != len(keys):
            raise ValueError(f'{what}: task keys must be unique')
        progress = Progress(len(tasks), what, enabled=self.progress)
        progress.steps = {t.key: t.steps for t in tasks}
        try:
            if self.kind == 'dask':
                results = self._run_dask(tasks, progress)
            elif self.kind == 'loky' and len(tasks) > 1:
                results = self._run_loky(tasks, progress)
            else:
                results = {}
                channel = _Direct(progress)
                for t in tasks:
                    key, results[t.key] = _call(t.key, t.fn, t.kwargs, Ticker(
                        channel, t.key) if t.steps and progress.enabled else None)
                    progress.done(key)
        finally:
            progress.close()
        return results

    def _run_loky(self, tasks, progress):
        from joblib import delayed, Parallel
        order = sorted(tasks, key=lambda t: -t.size)
        manager, channel, drain = None, None, None
        if progress.enabled and any(t.steps for t in tasks):
            manager = multiprocessing.get_context('spawn').Manager()   # no fork: threads
            channel = manager.Queue()
            drain = _Drain(channel, progress)
        results = {}
        try:
            calls = (delayed(_call)(t.key, t.fn, t.kwargs,
                                    Ticker(channel, t.key) if channel and t.steps else None)
                     for t in order)
            parallel = Parallel(n_jobs=min(self.jobs, len(tasks)), backend='loky',
                                return_as='generator_unordered')
            for key, result in parallel(calls):
                results[key] = result
                if drain is not None:
                    drain.flush()
                progress.done(key)
        finally:
            if drain is not None:
                drain.close()
            if manager is not None:
                manager.shutdown()
        return results

    def _run_dask(self, tasks, progress):
        from distributed import as_completed, Queue
        client = self.dask_client()
        channel, drain = None, None
        if progress.enabled and any(t.steps for t in tasks):
            channel = Queue(f'fhmm_ros-progress-{uuid.uuid4().hex}', client=client)
            drain = _Drain(channel, progress)
        run = uuid.uuid4().hex[:12]
        order = sorted(tasks, key=lambda t: -t.size)
        futures = [client.submit(_call, t.key, t.fn, t.kwargs,
                                 Ticker(channel, t.key) if channel and t.steps else None,
                                 key=f'fhmm_ros-{run}-{i}', pure=False)
                   for i, t in enumerate(order)]
        results = {}
        try:
            for future in as_completed(futures, loop=client.loop):
                key, result = future.result()
                results[key] = result
                if drain is not None:
                    drain.flush()
                progress.done(key)
        finally:
            if drain is not None:
                drain.close()
            for future in futures:
                future.release()
        return results


def runner_of(jobs=1, scheduler=None, progress=True):
    """Return jobs itself when it is a Runner, else a Runner(jobs, scheduler, progress)."""
    if isinstance(jobs, Runner):
        return jobs
    return Runner(jobs, scheduler, progress)
