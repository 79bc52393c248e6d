#!/usr/bin/python3
"""Offline checks of the cluster files that docs/cluster.md shows.

  check_cluster_files.py docs ROOT
      docs/cluster.md shows each shipped file (scripts/slurm/*.sbatch,
      deploy/k8s/*.yaml) exactly, in a fenced block right after a line naming
      its path, and shows no other sbatch script or manifest.
  check_cluster_files.py k8s ROOT [STRIDER_CLIENT STRIDER_SERVER]
      The Kubernetes manifests, without a cluster (kubectl --dry-run=client
      still asks an API server for its resource types): every key is one
      the API knows for these kinds (a small schema of the fields used, so a
      typo or a misplaced field fails), required fields and types, then what
      the API server cannot see: selectors match pod labels, mounts name
      declared volumes, the Service points at the server's port, the clients'
      --connect names that Service, their --threads is their CPU limit,
      --token-file lies in the secret's mount
      and is readable by the non-root user, the secret is the one the docs
      create, the database is on the persistent volume, and every flag is
      one the built strider-client / strider-server accepts (--help).
Exit 0 when all hold, 1 with one line per problem, 77 (skip) without PyYAML.
"""
import os
import re
import subprocess
import sys

DOC = "docs/cluster.md"
SHIPPED_DIRS = {"scripts/slurm": ".sbatch", "deploy/k8s": ".yaml"}

problems = []


def problem(where, what):
    problems.append(f"{where}: {what}")


# ------------------------------------------------------------------ docs

def fenced_blocks(text):
    """(line naming the block, language, body) for each ``` block."""
    lines = text.split("\n")
    blocks, i = [], 0
    while i < len(lines):
        m = re.match(r"^```(\w*)\s*$", lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        while j < len(lines) and lines[j] != "```":
            j += 1
        k = i - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        caption = lines[k] if k >= 0 else ""
        blocks.append((caption, m.group(1), "\n".join(lines[i + 1:j]) + "\n"))
        i = j + 1
    return blocks


def shipped_files(root):
    out = []
    for d, ext in SHIPPED_DIRS.items():
        full = os.path.join(root, d)
        if os.path.isdir(full):
            out += [f"{d}/{n}" for n in sorted(os.listdir(full)) if n.endswith(ext)]
    return out


def check_docs(root):
    text = open(os.path.join(root, DOC), encoding="utf-8").read()
    blocks = fenced_blocks(text)
    files = shipped_files(root)
    if not files:
        problem(DOC, "no shipped cluster files found under " + ", ".join(SHIPPED_DIRS))
    shown = set()
    for caption, lang, body in blocks:
        named = [f for f in files if f"`{f}`" in caption]
        if named:
            f = named[0]
            shown.add(f)
            if body != open(os.path.join(root, f), encoding="utf-8").read():
                problem(DOC, f"the block after `{f}` differs from the file")
        elif lang == "yaml" or body.startswith("#!/bin/bash\n#SBATCH"):
            problem(DOC, f"a {lang or 'sbatch'} block not captioned with a shipped file: {caption.strip()!r}")
    for f in files:
        if f not in shown:
            problem(DOC, f"{f} is not shown (a line naming `{f}`, then the file in a fenced block)")


# ------------------------------------------------------------------ schema
# A field spec is a type name, a dict (an object with these keys; "!" marks
# a required key), or a one-element list (a list of that spec).

LABELS = "labels"          # map of string to string
QTY_CPU, QTY_MEM = "cpu", "memory"
RESOURCES = {"requests": "resourcelist", "limits": "resourcelist"}
METADATA = {"!name": "dns", "namespace": "dns", LABELS: LABELS, "annotations": LABELS}
SECURITY = {"runAsNonRoot": bool, "runAsUser": int, "runAsGroup": int, "fsGroup": int}
CONTAINER = {
    "!name": "dns", "!image": str, "command": [str], "args": [str], "workingDir": str,
    "ports": [{"name": str, "!containerPort": "port", "protocol": str}],
    "env": [{"!name": str, "value": str}],
    "resources": RESOURCES,
    "volumeMounts": [{"!name": "dns", "!mountPath": "abspath", "readOnly": bool, "subPath": str}],
    "readinessProbe": {"tcpSocket": {"!port": "port"}, "initialDelaySeconds": int, "periodSeconds": int},
    "securityContext": {"runAsNonRoot": bool, "runAsUser": int, "readOnlyRootFilesystem": bool},
}
POD = {
    "!containers": [CONTAINER],
    "volumes": [{"!name": "dns", "secret": {"!secretName": "dns", "defaultMode": "mode"},
                 "persistentVolumeClaim": {"!claimName": "dns"}}],
    "securityContext": SECURITY, "terminationGracePeriodSeconds": int,
}
TEMPLATE = {"!metadata": {LABELS: LABELS}, "!spec": POD}
SELECTOR = {"!matchLabels": LABELS}
KINDS = {
    ("apps/v1", "Deployment"): {"replicas": int, "!selector": SELECTOR, "!template": TEMPLATE},
    ("apps/v1", "StatefulSet"): {
        "replicas": int, "!selector": SELECTOR, "!template": TEMPLATE, "!serviceName": "dns",
        "volumeClaimTemplates": [{"!metadata": {"!name": "dns"}, "!spec": {
            "!accessModes": ["accessmode"], "!resources": {"!requests": {"!storage": QTY_MEM}}}}]},
    ("v1", "Service"): {"selector": LABELS, "clusterIP": str, "type": str,
                        "!ports": [{"name": str, "!port": "port", "targetPort": "port", "protocol": str}]},
}

DNS = re.compile(r"^[a-z0-9]([-a-z0-9]*[a-z0-9])?$")
CPU = re.compile(r"^(\d+(\.\d+)?|\d+m)$")
MEM = re.compile(r"^\d+(Ki|Mi|Gi|Ti|k|M|G|T)?$")


def cpu_value(q):
    return int(q[:-1]) / 1000 if q.endswith("m") else float(q)


def check_value(where, spec, v):
    if isinstance(spec, dict):
        if not isinstance(v, dict):
            return problem(where, f"expected an object, got {v!r}")
        keys = {k.lstrip("!"): k for k in spec}
        for k in v:
            if k not in keys:
                problem(where, f"unknown field {k!r}")
            else:
                check_value(f"{where}.{k}", spec[keys[k]], v[k])
        for k in spec:
            if k.startswith("!") and k[1:] not in v:
                problem(where, f"missing {k[1:]!r}")
    elif isinstance(spec, list):
        if not isinstance(v, list) or not v:
            return problem(where, f"expected a non-empty list, got {v!r}")
        for i, item in enumerate(v):
            check_value(f"{where}[{i}]", spec[0], item)
    elif spec in (int, str, bool):
        # YAML's true is a bool and bool is an int in Python: keep them apart.
        if not isinstance(v, spec) or (spec is int and isinstance(v, bool)):
            problem(where, f"expected {spec.__name__}, got {v!r}")
    elif spec == LABELS:
        if not isinstance(v, dict) or not all(isinstance(x, str) for x in list(v) + list(v.values())):
            problem(where, f"expected a map of strings, got {v!r}")
    elif spec == "dns":
        if not isinstance(v, str) or len(v) > 63 or not DNS.match(v):
            problem(where, f"{v!r} is not a DNS-1123 label")
    elif spec == "port":
        if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 65535:
            problem(where, f"{v!r} is not a port number")
    elif spec == "abspath":
        if not isinstance(v, str) or not v.startswith("/"):
            problem(where, f"{v!r} is not an absolute path")
    elif spec == "mode":
        if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 0o777:
            problem(where, f"{v!r} is not a file mode (0000-0777)")
    elif spec == "accessmode":
        if v not in ("ReadWriteOnce", "ReadOnlyMany", "ReadWriteMany", "ReadWriteOncePod"):
            problem(where, f"{v!r} is not an access mode")
    elif spec == "resourcelist":
        if not isinstance(v, dict):
            return problem(where, f"expected an object, got {v!r}")
        for k, q in v.items():
            pattern = {QTY_CPU: CPU, QTY_MEM: MEM}.get(k)
            if pattern is None:
                problem(where, f"unknown resource {k!r}")
            elif not isinstance(q, str) or not pattern.match(q):
                problem(f"{where}.{k}", f"{q!r} is not a {k} quantity (write it quoted)")
    elif spec in (QTY_CPU, QTY_MEM):
        if not isinstance(v, str) or not (CPU if spec == QTY_CPU else MEM).match(v):
            problem(where, f"{v!r} is not a {spec} quantity")
    else:
        raise AssertionError(spec)


# ------------------------------------------------------------------ meaning

def flag_value(args, flag):
    return args[args.index(flag) + 1] if flag in args and args.index(flag) + 1 < len(args) else None


def accepted_flags(binary):
    try:
        out = subprocess.run([binary, "--help"], capture_output=True, text=True, timeout=10)
    except OSError as e:
        problem(binary, f"cannot run --help: {e}")
        return None
    return set(re.findall(r"--[a-z][a-z-]*", out.stdout + out.stderr))


def check_pod(where, pod, secret_name, services, claims, binaries):
    volumes = {v["name"]: v for v in pod.get("volumes", [])}
    sec = pod.get("securityContext", {})
    for c in pod["containers"]:
        cw = f"{where}.containers[{c['name']}]"
        mounts = {}
        for m in c.get("volumeMounts", []):
            if m["name"] not in volumes and m["name"] not in claims:
                problem(cw, f"mounts {m['name']!r}, which is neither a volume nor a volume claim template")
            mounts[m["mountPath"].rstrip("/")] = m["name"]

        def volume_of(path):
            d = os.path.dirname(path)
            while d not in mounts and d not in ("", "/"):
                d = os.path.dirname(d)
            return mounts.get(d)

        res = c.get("resources", {})
        for k in (QTY_CPU,):
            req, lim = res.get("requests", {}).get(k), res.get("limits", {}).get(k)
            if req and lim and CPU.match(req) and CPU.match(lim) and cpu_value(req) > cpu_value(lim):
                problem(cw, f"{k} request {req} above its limit {lim}")
        args = c.get("command", []) + c.get("args", [])
        program = args[0] if args else ""
        if program not in ("strider-client", "strider-server"):
            problem(cw, f"runs {program!r}, not strider-client or strider-server")
            continue
        if program in binaries and binaries[program] is not None:
            for a in args[1:]:
                if a.startswith("--") and a not in binaries[program]:
                    problem(cw, f"{program} has no flag {a} (see {program} --help)")
        token = flag_value(args, "--token-file")
        if token is None:
            problem(cw, "no --token-file: the cluster is not on loopback")
        else:
            v = volumes.get(volume_of(token) or "", {})
            if "secret" not in v:
                problem(cw, f"--token-file {token} is not in a mounted secret")
            else:
                if v["secret"]["secretName"] != secret_name:
                    problem(cw, f"mounts secret {v['secret']['secretName']!r}; {DOC} creates {secret_name!r}")
                mode = v["secret"].get("defaultMode", 0o644)
                non_root = sec.get("runAsNonRoot") or sec.get("runAsUser", 0) != 0
                if non_root and not (mode & 0o004 or (mode & 0o040 and "fsGroup" in sec)):
                    problem(cw, f"the token (mode {mode:04o}) is unreadable by the non-root user: "
                                "needs group read and fsGroup")
        if program == "strider-client":
            target = flag_value(args, "--connect") or ""
            host, _, port = target.rpartition(":")
            svc = services.get(host)
            if svc is None:
                problem(cw, f"--connect {target!r} names no Service of these manifests")
            elif not port.isdigit() or int(port) not in [p["port"] for p in svc["spec"]["ports"]]:
                problem(cw, f"--connect {target!r}: Service {host} has no port {port}")
            limit = res.get("limits", {}).get(QTY_CPU)
            threads = flag_value(args, "--threads")
            if limit and (threads is None or not threads.isdigit() or not CPU.match(limit) or float(threads) != cpu_value(limit)):
                problem(cw, f"--threads {threads} is not the CPU limit {limit}: without it a client "
                            "starts one thread per core of the node")
        else:
            listen = flag_value(args, "--listen") or ""
            port = listen.rpartition(":")[2]
            if not listen.startswith("0.0.0.0:") or not port.isdigit():
                problem(cw, f"--listen {listen!r}: a pod's server must listen on 0.0.0.0:PORT")
            elif int(port) not in [p["containerPort"] for p in c.get("ports", [])]:
                problem(cw, f"--listen port {port} is not a containerPort")
            db = flag_value(args, "--db") or ""
            if volume_of(db) not in claims:
                problem(cw, f"--db {db!r} is not on a persistent volume claim: the database would die with the pod")


def check_k8s(root, client_bin=None, server_bin=None):
    import yaml  # imported here so the docs check runs without PyYAML

    docs = open(os.path.join(root, DOC), encoding="utf-8").read()
    m = re.search(r"kubectl create secret generic ([a-z0-9-]+) --from-file=token=", docs)
    secret_name = m.group(1) if m else None
    if not secret_name:
        problem(DOC, "no `kubectl create secret generic NAME --from-file=token=...` line")
    dockerfile = open(os.path.join(root, "docker/Dockerfile"), encoding="utf-8").read()
    if re.search(r"^\s*ENTRYPOINT", dockerfile, re.M):
        problem("docker/Dockerfile", "has an ENTRYPOINT: the manifests' args would be passed to it")
    binaries = {}
    if client_bin:
        binaries["strider-client"] = accepted_flags(client_bin)
    if server_bin:
        binaries["strider-server"] = accepted_flags(server_bin)

    objects = []
    files = [f for f in shipped_files(root) if f.endswith(".yaml")]
    if not files:
        problem("deploy/k8s", "no manifests")
    for f in files:
        try:
            docs_in_file = [d for d in yaml.safe_load_all(open(os.path.join(root, f), encoding="utf-8")) if d]
        except yaml.YAMLError as e:
            problem(f, f"not YAML: {e}")
            continue
        for d in docs_in_file:
            where = f"{f}:{d.get('kind', '?')}/{(d.get('metadata') or {}).get('name', '?')}"
            spec = KINDS.get((d.get("apiVersion"), d.get("kind")))
            if spec is None:
                problem(where, f"unchecked apiVersion/kind {d.get('apiVersion')}/{d.get('kind')}")
                continue
            before = len(problems)
            check_value(where, {"!apiVersion": str, "!kind": str, "!metadata": METADATA, "!spec": spec}, d)
            if len(problems) == before:
                objects.append((where, d))

    services = {d["metadata"]["name"]: d for _, d in objects if d["kind"] == "Service"}
    workloads = [(w, d) for w, d in objects if d["kind"] in ("Deployment", "StatefulSet")]
    for where, d in workloads:
        spec = d["spec"]
        labels = spec["template"]["metadata"].get(LABELS, {})
        if not set(spec["selector"]["matchLabels"].items()) <= set(labels.items()):
            problem(where, "selector.matchLabels do not match the pod template's labels")
        claims = {t["metadata"]["name"] for t in spec.get("volumeClaimTemplates", [])}
        if d["kind"] == "StatefulSet" and spec["serviceName"] not in services:
            problem(where, f"serviceName {spec['serviceName']!r} is no Service of these manifests")
        check_pod(f"{where}.spec.template.spec", spec["template"]["spec"], secret_name, services, claims, binaries)
    for where, svc in services.items():
        sel = set(svc["spec"].get("selector", {}).items())
        pods = [d for _, d in workloads if sel and sel <= set(d["spec"]["template"]["metadata"].get(LABELS, {}).items())]
        if not pods:
            problem(f"Service/{where}", "selects no pod of these manifests")
        for p in svc["spec"]["ports"]:
            target = p.get("targetPort", p["port"])
            exposed = [cp["containerPort"] for d in pods for c in d["spec"]["template"]["spec"]["containers"]
                       for cp in c.get("ports", [])]
            if pods and target not in exposed:
                problem(f"Service/{where}", f"port {target} is no containerPort of the pods it selects")
    kinds = sorted(d["kind"] for _, d in objects)
    return f"{len(objects)} objects ({', '.join(kinds)}) in {len(files)} files"


def main(argv):
    if len(argv) < 3 or argv[1] not in ("docs", "k8s"):
        print(__doc__, file=sys.stderr)
        return 2
    root = argv[2]
    if argv[1] == "docs":
        check_docs(root)
        summary = f"{len(shipped_files(root))} files shown exactly in {DOC}"
    else:
        try:
            import yaml  # noqa: F401
        except ImportError:
            print("SKIP: PyYAML missing (python3-yaml; scripts/install-deps.sh installs it)")
            return 77
        summary = check_k8s(root, *argv[3:5])
    for p in problems:
        print(p)
    if problems:
        print(f"FAILED: {len(problems)} problems")
        return 1
    print("ok: " + summary)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
