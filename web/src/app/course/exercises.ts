// The exercises shipped in public/exercises/, in the order of the book, for the Course menu.
export const EXERCISES: { file: string; title: string }[] = [{ file: 'mesh-traversal.md', title: 'Mesh traversal' }];
