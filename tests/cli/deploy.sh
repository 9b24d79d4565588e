# deploy/ (issue 18): the Dockerfile, the Kubernetes manifests and the Slurm script are checked by
# hadolint, kubeconform and shellcheck where installed; otherwise (and as well) parsed here: the
# Dockerfile's instructions, the manifests as YAML with the fields an Indexed Job of regions needs,
# the scripts by bash -n. The plan/region/merge steps themselves run in tests/cli/regions.sh.
source "$(dirname "$0")/lib.sh"
D="$SRC/deploy"
check "regions.sh parses" bash -n "$D/regions.sh"
check "regions.sbatch parses" bash -n "$D/slurm/regions.sbatch"
check "regions.sbatch is an array job calling the region step" grep -q 'regions.sh" region "$RUN" "$SLURM_ARRAY_TASK_ID"' "$D/slurm/regions.sbatch"
# Dockerfile: every line an instruction or its continuation, FROM debian:12 first, the deps through
# scripts/install-deps.sh.
bad=$(awk 'BEGIN { cont = 0 }
  /^[[:space:]]*(#|$)/ { next }
  { if (!cont && $1 !~ /^(FROM|RUN|CMD|LABEL|EXPOSE|ENV|ADD|COPY|ENTRYPOINT|VOLUME|USER|WORKDIR|ARG|ONBUILD|STOPSIGNAL|HEALTHCHECK|SHELL)$/) print NR ": " $0
    cont = /\\$/ }' "$D/Dockerfile")
check "Dockerfile: only Dockerfile instructions${bad:+ (not: $bad)}" test -z "$bad"
check "Dockerfile: FROM debian:12 first" test "$(grep -m1 -v '^\s*\(#\|$\)' "$D/Dockerfile")" = "FROM debian:12"
check "Dockerfile: installs through scripts/install-deps.sh" grep -q '^RUN scripts/install-deps.sh' "$D/Dockerfile"
PY=/usr/bin/python3; [ -x "$PY" ] || PY=python3
if "$PY" -c 'import yaml' 2>/dev/null; then
  out=$("$PY" - "$D/kubernetes/regions.yaml" <<'PYEOF'
import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d]
kinds = {d["metadata"]["name"]: d for d in docs}
for name in ("lanemap-data", "lanemap-plan", "lanemap-regions", "lanemap-merge"):
    assert name in kinds, "missing " + name
job = kinds["lanemap-regions"]
assert job["apiVersion"] == "batch/v1" and job["kind"] == "Job", "regions is not a batch/v1 Job"
spec = job["spec"]
assert spec["completionMode"] == "Indexed", "not an Indexed Job"
assert int(spec["completions"]) > 0 and int(spec["parallelism"]) > 0
c = spec["template"]["spec"]["containers"][0]
assert "JOB_COMPLETION_INDEX" in " ".join(c["args"]) and "regions.sh region" in " ".join(c["args"]), "the region step does not take the completion index"
assert spec["template"]["spec"]["restartPolicy"] in ("Never", "OnFailure")
for d in docs:
    assert d["metadata"]["labels"]["step"] in ("volume", "plan", "regions", "merge")
    if d["kind"] == "Job":
        vols = d["spec"]["template"]["spec"]["volumes"]
        assert vols[0]["persistentVolumeClaim"]["claimName"] == "lanemap-data"
print("ok", len(docs))
PYEOF
  )
  check "kubernetes/regions.yaml: a volume, the plan, an Indexed Job of regions, the merge ($out)" test "${out%% *}" = ok
else
  echo "SKIP (part): python3-yaml missing, the manifests are not parsed"
fi
command -v hadolint >/dev/null && check "hadolint" hadolint "$D/Dockerfile"
command -v kubeconform >/dev/null && check "kubeconform" kubeconform -strict -summary "$D/kubernetes/regions.yaml"
command -v shellcheck >/dev/null && check "shellcheck" shellcheck -S warning "$D/regions.sh" "$D/slurm/regions.sbatch"
finish
