/* uk_post — what ukiyane-post makes of a case or results file. */
#ifndef UK_POST_H
#define UK_POST_H

/* Write the VTK view of a case file (or of a results file's initial state):
 * DIR/mesh.vtk (boundary with tags) and DIR/roof.vtk (particles, when the
 * case has a roof).  Prints nothing. *n_written gets the number of files. */
int uk_post_case_vtk(const char *h5_path, const char *dir, int *n_written);

#endif
