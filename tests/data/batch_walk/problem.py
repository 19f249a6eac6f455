"""Walk the number line by random steps (a batch test fixture): 'ok' solves, 'crash' kills its
own process, 'hang' sleeps in a stream that swallows every signal,
'masked' also blocks SIGALRM first."""
import os
import random
import signal
import sys
import time


def steps(x):
    while True:
        yield (x + random.choice([1, 2, 3]),)


def crashing(x):
    os.kill(os.getpid(), signal.SIGKILL)
    yield (x + 1,)


def hanging(x):
    print("hanging", file=sys.stderr, flush=True)  # the Ctrl-C tests wait for this line
    while True:
        try:
            time.sleep(100)
        except BaseException:
            pass
    yield (x + 1,)


def deaf(x):
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGALRM})  # no in-process limit reaches it
    yield from hanging(x)


def make(sampler, goal):
    return {"init": [("Num", 0), ("At", 0)], "goal": ("At", goal),
            "streams": {"next": sampler, "Bad": lambda x: x % 5 == 4, "Len": lambda x, y: float(y - x) ** 2}}


def ok():
    """Reach 10 by random steps of 1 to 3."""
    return {**make(steps, 10), "scene": lambda: {"line": [0, 10], "bad": [4, 9]}}


def far():
    """Reach 13 by random steps of 1 to 3."""
    return make(steps, 13)


def crash():
    """The sampler kills its own process."""
    return make(crashing, 3)


def hang():
    """The sampler sleeps and swallows every signal."""
    return make(hanging, 3)


def masked():
    """The sampler blocks SIGALRM, then sleeps and swallows every signal."""
    return make(deaf, 3)


problems = {"ok": ok, "far": far, "crash": crash, "hang": hang, "masked": masked}
