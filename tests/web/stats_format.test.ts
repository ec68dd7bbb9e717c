import { describe, expect, it } from 'vitest';
import { formatStats } from '../../web/src/app/stats_format';
import { formatNumber } from '../../web/src/shared/format';
import type { MeshStats } from '../../web/src/engine/types';

const base: MeshStats = {
  vertices: 1839,
  edges: 5511,
  faces: 3674,
  components: 1,
  boundary_loops: 0,
  genus: 0,
  euler_characteristic: 2,
  manifold: true,
  point_cloud: false,
  triangle_mesh: true,
  max_face_degree: 3,
  isolated_vertices: 0,
  bbox: { min: [-1, -2, -3], max: [1, 2, 3], diagonal: 7.48 },
  area: 12,
  volume: 3.5,
  edge_length: { min: 0.1, max: 0.2, mean: 0.15, stddev: 0.01 },
  attributes: { normals: false, colors: false, texcoords: false },
  fields: [],
  vector_fields: [],
  repairs: {
    non_manifold_edges: 0,
    inconsistent_edges: 0,
    non_manifold_vertices: 0,
    added_vertices: 0,
    degenerate_faces: 0,
  },
  warnings: [],
};

describe('statistics panel text', () => {
  it('formats counts with separators and sizes with 3 digits', () => {
    const t = formatStats(base);
    expect(t.fields['stats-vertices']).toBe('1,839');
    expect(t.fields['stats-genus']).toBe('0');
    expect(t.fields['stats-bbox']).toBe('2 × 4 × 6');
    expect(t.note).toMatch(/Closed; volume 3.5/);
  });

  it('shows what the reader skipped or could not read', () => {
    const cut = formatStats({
      ...base,
      point_cloud: true,
      faces: 0,
      warnings: ['OBJ: the file ends inside its vertex block (line 12); loaded 10 vertices as a point cloud'],
    });
    expect(cut.note).toMatch(
      /Warning: OBJ: the file ends inside its vertex block \(line 12\); loaded 10 vertices as a point cloud\./,
    );
  });

  it('says what was repaired and hides mesh-only fields for point clouds', () => {
    const repaired = formatStats({ ...base, manifold: false, repairs: { ...base.repairs, non_manifold_vertices: 2 } });
    expect(repaired.fields['stats-manifold']).toBe('no (repaired)');
    expect(repaired.note).toMatch(/2 non-manifold vertices split/);
    const cloud = formatStats({ ...base, point_cloud: true, faces: 0 });
    expect(cloud.fields['stats-genus']).toBe('–');
    expect(cloud.note).toMatch(/Point cloud/);
  });

  it('formats small and large numbers readably', () => {
    expect(formatNumber(0.000123)).toBe('1.230e-4');
    expect(formatNumber(3.14159)).toBe('3.142');
    expect(formatNumber(12345678)).toBe('12,345,678');
  });
});
