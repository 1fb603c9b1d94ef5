"""python -m cheetahrpc: small command-line front end of the package.

  python -m cheetahrpc solve INSTANCE.json [--plan]   one JSON object per file: name, status (the plan's status
                                                      as the C API gives it), status_name (when the library can
                                                      name it), iterations, cost, solve_time_s, num_segments
                                                      (--plan adds the plan's arrays); exit 3 if a solve failed
  python -m cheetahrpc info                           library file, version, data folder
"""
import argparse
import json
import os
import sys

from . import _lib, errors, rpc


def _solve(args):
    failed = False
    for path in args.instances:
        try:
            plan = rpc.solve_instance_file(path)
        except errors.SolverError as e:
            plan, failed = e.plan, True
            print(f"cheetahrpc: {e}", file=sys.stderr)
        out = {"name": os.path.splitext(os.path.basename(path))[0]}
        try:  # the instance's own name, as rpc-bench reports it
            out["name"] = rpc.load_instance(path).get("name") or out["name"]
        except errors.CheetahError:
            pass
        out.update({"status": plan.status})
        name = plan.status_name
        if name is not None:
            out["status_name"] = name
        if hasattr(plan, "ipopt_status"):
            out["ipopt_status"] = plan.ipopt_status
        out.update({"iterations": plan.iterations, "cost": plan.cost, "solve_time_s": plan.solve_time_s,
                    "num_segments": plan.num_segments})
        if args.plan:
            out["plan"] = plan.to_dict()
        print(json.dumps(out))
    return 3 if failed else 0


def _info(_args):
    lib = _lib.load_library()
    print(json.dumps({"library": lib.path, "version": lib.fn("cheetah_version")().decode(),
                      "data_root": _lib.data_root(), "controller": lib.has("cheetah_controller_create_ex")}))
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m cheetahrpc", description="cheetah-rpc from Python")
    sub = ap.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("solve", help="solve rpc-bench instance files (rpc-bench --write-instances DIR)")
    s.add_argument("instances", nargs="+", metavar="INSTANCE.json")
    s.add_argument("--plan", action="store_true", help="include the plan's arrays")
    s.set_defaults(fn=_solve)
    i = sub.add_parser("info", help="where the library was found")
    i.set_defaults(fn=_info)
    args = ap.parse_args(argv)
    try:
        return args.fn(args)
    except errors.CheetahError as e:
        print(f"cheetahrpc: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
