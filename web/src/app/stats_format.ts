// Text for the statistics panel: pure functions, so they are tested in Node.
import type { MeshStats } from '../engine/types';
import { formatNumber } from '../shared/format';

export interface StatsText {
  /** Text per data-testid. */
  fields: Record<string, string>;
  note: string;
}

export function formatStats(s: MeshStats): StatsText {
  const size = s.bbox.min.length === 3 ? s.bbox.max.map((m, i) => m - s.bbox.min[i]) : [];
  const fields: Record<string, string> = {
    'stats-vertices': formatNumber(s.vertices),
    'stats-edges': s.point_cloud ? '–' : formatNumber(s.edges),
    'stats-faces': formatNumber(s.faces),
    'stats-components': s.point_cloud ? '–' : formatNumber(s.components),
    'stats-boundary-loops': s.point_cloud ? '–' : formatNumber(s.boundary_loops),
    'stats-genus': s.point_cloud ? '–' : formatNumber(s.genus),
    'stats-manifold': s.point_cloud ? '–' : s.manifold ? 'yes' : 'no (repaired)',
    'stats-bbox': size.length ? size.map((v) => formatNumber(Number(v.toPrecision(3)))).join(' × ') : '–',
  };
  const notes: string[] = [];
  if (s.point_cloud) notes.push('Point cloud.');
  else if (!s.triangle_mesh) notes.push(`Polygon mesh (up to ${s.max_face_degree} sides).`);
  const r = s.repairs;
  if (!s.manifold) {
    const parts = [];
    if (r.non_manifold_edges) parts.push(`${r.non_manifold_edges} non-manifold edges cut`);
    if (r.inconsistent_edges) parts.push(`${r.inconsistent_edges} inconsistently oriented edges cut`);
    if (r.non_manifold_vertices) parts.push(`${r.non_manifold_vertices} non-manifold vertices split`);
    notes.push(`Repaired on load: ${parts.join(', ')}.`);
  }
  if (r.degenerate_faces) notes.push(`${r.degenerate_faces} degenerate faces dropped.`);
  for (const w of s.warnings) notes.push(`Warning: ${w}.`);
  if (!s.point_cloud && s.boundary_loops === 0 && s.volume !== undefined)
    notes.push(`Closed; volume ${formatNumber(s.volume)}.`);
  return { fields, note: notes.join(' ') };
}
