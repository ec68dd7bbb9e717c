// The exercises shipped in public/exercises/, in the order of the book, for the Course menu
// (tests/web/exercises.test.ts checks each against a solution).
export const EXERCISES: { file: string; title: string }[] = [
  { file: 'mesh-traversal.md', title: 'Mesh traversal (ch. 5)' },
  { file: 'curvature.md', title: 'Gaussian curvature (ch. 8)' },
  { file: 'laplacian-smoothing.md', title: 'Laplacian smoothing (ch. 9)' },
  { file: 'qem.md', title: 'Quadric error metrics (ch. 10)' },
  { file: 'parametrization.md', title: 'Tutte’s embedding (ch. 11)' },
  { file: 'kd-tree-search.md', title: 'kD-tree search (ch. 12)' },
  { file: 'icp.md', title: 'Iterative closest points (ch. 15)' },
  { file: 'marching-cubes.md', title: 'Marching cubes (ch. 18)' },
];
