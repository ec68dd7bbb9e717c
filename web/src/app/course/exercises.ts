// The exercises shipped in public/exercises/, in the order of the book, for the Course menu
// (tests/web/exercises.test.ts checks each against a solution).
export const EXERCISES: { file: string; title: string }[] = [
  { file: 'mesh-traversal.md', title: 'Mesh traversal (ch. 5)' },
  { file: 'curvature.md', title: 'Gaussian curvature (ch. 8)' },
  { file: 'laplacian-smoothing.md', title: 'Laplacian smoothing (ch. 9)' },
  { file: 'kd-tree-search.md', title: 'kD-tree search (ch. 12)' },
];
