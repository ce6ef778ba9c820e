"""Chunks run in local processes or on a Dask cluster, each yielded as it finishes."""

from __future__ import annotations

import os
import time
import uuid
from collections.abc import Callable, Iterator
from typing import Any, NamedTuple

import cv2

from ..courts.model import Court
from ..frames.result import FrameRecord
from .plan import Chunk
from .run import RunOptions, error_message, stream_chunk


class ParallelError(RuntimeError):
    """A parallel run cannot start or go on (no dask, no scheduler, a worker process died)."""


class ChunkOutcome(NamedTuple):
    """Records of a chunk as its worker sent them: its position in the plan, the records
    (those done since the last), and whether the chunk is ``finished`` (then, where its
    calibration raised, the error: the records were those of the frames before it)."""

    position: int
    chunk: Chunk
    records: list[FrameRecord]
    error: str | None = None
    finished: bool = True


#: how often (s) a worker looks whether the process that started it is still there
PARENT_POLL_S = 1.0
#: how long (s) the parent waits for a finished chunk's last records to come through
RECORDS_WAIT_S = 30.0
#: how long (s) the parent waits at most for news of a worker before it looks again
POLL_S = 0.2

_to_parent: Any = None  # a local worker process's queue of records to its parent


def _init_worker(to_parent: Any) -> None:  # pragma: no cover - runs in the worker processes
    import signal
    import threading

    global _to_parent
    _to_parent = to_parent
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops us
    cv2.setNumThreads(1)  # one process per core
    parent = os.getppid()
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True).start()


def _exit_with_parent(parent: int) -> None:  # pragma: no cover - runs in the worker processes
    """Exit this worker once its parent is gone (killed, even by SIGKILL, which it cannot
    handle): an orphaned worker would otherwise wait for tasks for ever."""
    import time

    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)


def _stream_to_parent(position: int, chunk: Chunk, court: Court | str,
                      options: RunOptions) -> tuple[int, str | None]:  # pragma: no cover
    """A local worker's task: the chunk's records sent to the parent as they are done."""
    return stream_chunk(chunk, court, options,
                        lambda records: _to_parent.put((position, records)))


def _stream_to_queue(position: int, chunk: Chunk, court: Court | str, options: RunOptions,
                     queue_name: str) -> tuple[int, str | None]:  # pragma: no cover
    """A Dask worker's task: the chunk's records put on the run's queue as they are done."""
    import distributed

    queue = distributed.Queue(queue_name)
    return stream_chunk(chunk, court, options, lambda records: queue.put((position, records)))


class ParallelRunner:
    """Runs chunks in local processes (``workers``; 0 or None: one per CPU core) or, with
    ``scheduler`` (``tcp://host:port``), on a Dask distributed cluster, yielding each chunk as
    it finishes (any order)::

        with ParallelRunner(workers=4) as runner:
            for outcome in runner.run(plan_chunks(inputs, 500), court):
                ...

    Dask workers need fivepoint_sports installed and must read the inputs at the same
    (absolute) paths. :meth:`start` (or entering) raises :class:`ParallelError` when dask is
    not installed or the scheduler cannot be reached; leaving on an exception cancels the
    chunks not done and stops the local worker processes.
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None,
                 connect_timeout_s: float = 10.0) -> None:
        self.workers = workers or os.cpu_count() or 1
        self.scheduler = scheduler
        self.connect_timeout_s = connect_timeout_s
        self._pool: Any = None
        self._client: Any = None
        self._futures: set[Any] = set()  # submitted, not yet yielded
        self._records: Any = None  # the local workers' queue of records

    def start(self) -> ParallelRunner:
        if self._pool is not None or self._client is not None:
            return self
        if self.scheduler is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            context = multiprocessing.get_context("spawn")
            self._records = context.Queue()
            self._pool = ProcessPoolExecutor(self.workers, mp_context=context,
                                             initializer=_init_worker,
                                             initargs=(self._records,))
            return self
        try:
            import distributed
        except ImportError:
            raise ParallelError("--scheduler needs dask: pip install 'dask[distributed]' (or "
                                "the fivepoint-sports[dask] extra)") from None
        try:
            self._client = distributed.Client(self.scheduler,
                                              timeout=f"{self.connect_timeout_s}s")
        except Exception as exc:  # OSError, TimeoutError, ValueError (bad address), ...
            raise ParallelError(f"cannot reach the Dask scheduler at {self.scheduler}: "
                                f"{exc}") from None
        return self

    def __enter__(self) -> ParallelRunner:
        return self.start()

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        self.close(abort=exc_type is not None)

    def run(self, chunks: list[Chunk], court: Court | str, options: RunOptions | None = None,
            ) -> Iterator[ChunkOutcome]:
        """Submit every chunk; yield its records as its worker sends them (every
        :data:`~fivepoint_sports.batch.run.STREAM_EVERY_S` seconds), any chunk's in any
        order, and a last outcome, ``finished``, once all have come. A chunk whose
        calibration raised comes with ``error`` (its records were those of the frames before
        it; the others stay undone: a resumed run does them)."""
        self.start()
        options = options or RunOptions()
        if self._client is not None:
            yield from self._run_dask(chunks, court, options)
            return
        from concurrent.futures import FIRST_COMPLETED, wait
        from concurrent.futures.process import BrokenProcessPool
        from queue import Empty

        def done_tasks(pending: dict[Any, int]) -> set[Any]:
            return wait(pending, timeout=POLL_S, return_when=FIRST_COMPLETED).done

        def records_sent() -> list[tuple[int, list[FrameRecord]]]:
            out = []
            try:
                while True:
                    out.append(self._records.get_nowait())
            except Empty:
                return out

        def outcome(fut: Any) -> tuple[int, str | None]:
            try:
                return fut.result()
            except BrokenProcessPool as exc:
                raise ParallelError(f"a worker process died ({exc})") from None
            except Exception as exc:  # the task could not run or return (a pickling error)
                return 0, error_message(exc)

        pending = {self._pool.submit(_stream_to_parent, i, chunk, court, options): i
                   for i, chunk in enumerate(chunks)}
        yield from self._collect(chunks, pending, done_tasks, records_sent, outcome)

    def _collect(self, chunks: list[Chunk], pending: dict[Any, int],
                 done_tasks: Callable[[dict[Any, int]], set[Any]],
                 records_sent: Callable[[], list[tuple[int, list[FrameRecord]]]],
                 outcome: Callable[[Any], tuple[int, str | None]]) -> Iterator[ChunkOutcome]:
        """The run's outcomes from its tasks ``pending`` (future: chunk position): the records
        sent as they come, and each chunk's last once its task is done and every record it
        sent has come (a task's result can overtake its last records)."""
        self._futures.update(pending)
        received = [0] * len(chunks)
        finished: dict[int, tuple[int, str | None, float]] = {}  # position: sent, error, when
        while pending or finished:
            for fut in done_tasks(pending) if pending else ():
                i = pending.pop(fut)
                self._futures.discard(fut)
                sent, error = outcome(fut)
                finished[i] = (sent, error, time.monotonic())
            for i, records in records_sent():
                received[i] += len(records)
                yield ChunkOutcome(i, chunks[i], list(records), finished=False)
            for i, (sent, error, when) in list(finished.items()):
                late = time.monotonic() - when > RECORDS_WAIT_S
                if received[i] >= sent or late:
                    del finished[i]
                    if late:
                        error = f"{sent - received[i]} of its records were lost on the way"
                    yield ChunkOutcome(i, chunks[i], [], error)
            if finished and not pending:
                time.sleep(POLL_S / 10)  # the last records are on their way

    def _run_dask(self, chunks: list[Chunk], court: Court | str,
                  options: RunOptions) -> Iterator[ChunkOutcome]:
        import distributed

        client = self._client
        court_data = client.scatter(court, broadcast=True, hash=False)
        queue_name = f"fivepoint-records-{uuid.uuid4().hex}"
        queue = distributed.Queue(queue_name, client=client)

        def lost(exc: BaseException) -> ParallelError:
            return ParallelError(f"lost the Dask scheduler at {self.scheduler} "
                                 f"({type(exc).__name__})")

        def done_tasks(pending: dict[Any, int]) -> set[Any]:
            try:
                return distributed.wait(list(pending), timeout=POLL_S,
                                        return_when="FIRST_COMPLETED").done
            except TimeoutError:
                return set()
            except Exception as exc:
                if client.status != "running":
                    raise lost(exc) from None
                return {fut for fut in pending if fut.done()}

        def records_sent() -> list[tuple[int, list[FrameRecord]]]:
            try:
                return queue.get(batch=True) if queue.qsize() else []
            except Exception as exc:  # the scheduler is gone
                raise lost(exc) from None

        def outcome(fut: Any) -> tuple[int, str | None]:
            try:
                return fut.result()
            except Exception as exc:  # KilledWorker, a lost connection, ...
                if client.status != "running":  # the scheduler is gone: no chunk can finish
                    raise lost(exc) from None
                return 0, error_message(exc)
            finally:
                fut.release()

        pending = {client.submit(_stream_to_queue, i, chunk, court_data, options, queue_name,
                                 pure=False): i for i, chunk in enumerate(chunks)}
        yield from self._collect(chunks, pending, done_tasks, records_sent, outcome)

    def close(self, abort: bool = False) -> None:
        """Shut down; with ``abort``, first cancel the chunks not done and stop the workers."""
        if self._pool is not None:
            pool, self._pool = self._pool, None
            if abort:
                for fut in self._futures:
                    fut.cancel()
                for process in list((getattr(pool, "_processes", None) or {}).values()):
                    if process.is_alive():
                        process.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
        if self._client is not None:
            client, self._client = self._client, None
            try:
                if abort and self._futures:
                    client.cancel(list(self._futures))
            finally:
                client.close()
        self._futures = set()

