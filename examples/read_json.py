"""Run `tamp solve --json` and read its one JSON object.

    python examples/read_json.py
"""
import json
import subprocess
import sys

out = subprocess.run([sys.executable, "-m", "tamp", "solve", "--json", "--seed", "3"],
                     capture_output=True, text=True)
doc = json.loads(out.stdout)
print("status:", doc["status"], "exit code:", out.returncode, "cost:", doc["cost"])
for step in doc["plan"] or []:
    print(step["action"], step["args"])
print("stream calls:", doc["stats"]["stream_calls"], "search calls:", doc["stats"]["search_calls"])
