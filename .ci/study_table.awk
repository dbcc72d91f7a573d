# Pools a study's summary.csv (and its runs/*.csv for the constraint columns) per task and
# controller into one markdown table row each: runs reached, P base and P template (median
# and largest over the targets), the smallest tissue stretch, the share of steps in which a
# budget or the stretch limit was binding, and how the runs that did not reach ended.
#   awk -v label=LABEL -f .ci/study_table.awk DIR/summary.csv DIR/runs/*.csv
# mawk-compatible (no asort).
function median(list,    n, v, i, j, t) {
  n = split(list, v, " ")
  for (i = 2; i <= n; ++i) { t = v[i] + 0; for (j = i - 1; j >= 1 && v[j] + 0 > t; --j) v[j + 1] = v[j]; v[j + 1] = t }
  return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
}
BEGIN { FS = "," }
FNR == 1 {
  file = FILENAME
  runs = (file ~ /\/runs\//)
  if (runs) {
    nb = nt = ns = 0
    for (i = 1; i <= NF; ++i) { if ($i == "base_budget_active") nb = i; if ($i == "template_budget_active") nt = i; if ($i == "stretch_active") ns = i }
    # <target>_<task>_<controller>.csv
    stem = file; sub(/.*\/runs\//, "", stem); sub(/\.csv$/, "", stem)
    split(stem, parts, "_"); key = parts[2] SUBSEP substr(stem, length(parts[1]) + length(parts[2]) + 3)
  }
  next
}
!runs {
  key = $5 SUBSEP $6
  if (!(key in n)) { order[++keys] = key }
  n[key]++
  reached[key] += $7
  pb[key] = pb[key] " " $10; pt[key] = pt[key] " " $11
  if (!(key in maxb) || $10 + 0 > maxb[key]) maxb[key] = $10 + 0
  if (!(key in maxt) || $11 + 0 > maxt[key]) maxt[key] = $11 + 0
  if (!(key in lam) || $12 + 0 < lam[key]) lam[key] = $12 + 0
  if ($13 != "goal") { other[key, $13]++; reasons[$13] = 1 }
  next
}
runs && FNR > 2 && (nb || nt || ns) {
  steps[key]++
  if ((nb && $nb == 1) || (nt && $nt == 1) || (ns && $ns == 1)) bound[key]++
}
END {
  for (k = 1; k <= keys; ++k) {
    key = order[k]; split(key, tc, SUBSEP)
    ends = ""
    for (r in reasons) if ((key, r) in other) ends = ends (ends == "" ? "" : ", ") other[key, r] " " r
    activity = (key in steps) && steps[key] > 0 ? sprintf("%.0f", 100 * bound[key] / steps[key]) : "–"
    printf "| %s | %s | %s | %d/%d | %.1f / %.1f | %.1f / %.1f | %.3f | %s | %s |\n", label, tc[1], tc[2], reached[key], n[key], median(pb[key]), maxb[key], median(pt[key]), maxt[key], lam[key], activity, ends == "" ? "" : ends
  }
}
