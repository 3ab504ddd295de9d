"""Runs the GUI tests inside the real FreeCAD GUI (under Xvfb), writes results, quits.

Started by ``scripts/suites/40-gui.sh`` as ``freecad tests/gui/run_gui_tests.py``. The tests
run from a QTimer inside FreeCAD's event loop. Results go to ``$FACETON_GUI_RESULTS``, one
line a test (``PASS name`` / ``FAIL name: message`` / ``SKIP name: reason``) and a last line
``DONE passed failed skipped``; screenshots to ``$FACETON_GUI_SHOTS``. Whatever happens,
the process ends with ``os._exit`` so no dialog can keep FreeCAD open.
"""

import os
import sys
import traceback

_HERE = os.path.dirname(os.path.abspath(__file__))
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)

RESULTS = os.environ.get("FACETON_GUI_RESULTS", "/tmp/faceton_gui_results.txt")
os.environ.setdefault("FACETON_GUI_NO_DIALOGS", "1")


def _flatten(suite):
    for t in suite:
        if hasattr(t, "__iter__"):
            yield from _flatten(t)
        else:
            yield t


def _run():
    import unittest
    out = open(RESULTS, "w")
    code = 1
    try:
        import gui_tests
        suite = unittest.defaultTestLoader.loadTestsFromModule(gui_tests)
        only = os.environ.get("FACETON_GUI_ONLY")      # a substring of test ids, for debugging
        if only:
            suite = unittest.TestSuite(t for t in _flatten(suite) if only in t.id())

        class Result(unittest.TextTestResult):
            def addSuccess(self, test):
                super().addSuccess(test)
                out.write(f"PASS {test.id()}\n")
                out.flush()

            def _fail(self, test, err):
                text = self._exc_info_to_string(err, test).strip()
                where = [ln.strip() for ln in text.splitlines() if ln.strip().startswith("File")]
                msg = text.splitlines()[-1]
                out.write(f"FAIL {test.id()}: {msg} [{where[-1] if where else ''}]\n")
                out.flush()
                with open(RESULTS + ".tracebacks", "a") as tb:
                    tb.write(f"== {test.id()}\n{text}\n")

            def addFailure(self, test, err):
                super().addFailure(test, err)
                self._fail(test, err)

            def addError(self, test, err):
                super().addError(test, err)
                self._fail(test, err)

            def addSkip(self, test, reason):
                super().addSkip(test, reason)
                out.write(f"SKIP {test.id()}: {reason}\n")
                out.flush()

        runner = unittest.TextTestRunner(stream=sys.stderr, verbosity=2, resultclass=Result)
        result = runner.run(suite)
        failed = len(result.failures) + len(result.errors)
        skipped = len(result.skipped)
        passed = result.testsRun - failed - skipped
        out.write(f"DONE {passed} {failed} {skipped}\n")
        code = 0 if failed == 0 and passed > 0 else 1
    except BaseException:
        out.write("FAIL runner: " + traceback.format_exc().replace("\n", " | ") + "\n")
    finally:
        out.close()
        sys.stderr.flush()
        sys.stdout.flush()
        os._exit(code)


def _watchdog(seconds):
    """A hung test (a dialog nobody answers, an endless loop) still ends the run."""
    import threading

    def fire():
        import faulthandler
        with open(RESULTS, "a") as f:
            f.write(f"FAIL watchdog: the GUI tests did not finish in {seconds} s\n")
        with open(RESULTS + ".tracebacks", "a") as f:
            f.write("== watchdog: stacks of all threads\n")
            f.flush()
            faulthandler.dump_traceback(f, all_threads=True)
        os._exit(3)

    t = threading.Timer(seconds, fire)
    t.daemon = True
    t.start()


def _start():
    from PySide import QtCore
    _watchdog(float(os.environ.get("FACETON_GUI_TIMEOUT", "600")))
    QtCore.QTimer.singleShot(200, _run)


_start()
