#include "uk_post.h"

#include <stdio.h>
#include <stdlib.h>

#include "uk_error.h"
#include "uk_fs.h"
#include "uk_h5io.h"
#include "uk_mesh.h"
#include "uk_roof.h"
#include "uk_vtk.h"

int uk_post_case_vtk(const char *h5_path, const char *dir, int *n_written)
{
    int status = UK_OK;
    uk_mesh *mesh = NULL;
    uk_roof *roof = NULL;
    char *scene_file = NULL;
    char path[4096];
    *n_written = 0;
    UK_CALL_GOTO(uk_h5io_case_read(h5_path, &mesh, &roof, NULL, &scene_file));
    UK_CALL_GOTO(uk_fs_mkdirs(dir));
    char title[256];
    snprintf(title, sizeof title, "ukiyane boundary mesh of %.200s", scene_file);
    snprintf(path, sizeof path, "%s/mesh.vtk", dir);
    UK_CALL_GOTO(uk_vtk_write_mesh(path, mesh, NULL, NULL, 0, NULL, 0, title));
    (*n_written)++;
    if (roof) {
        snprintf(title, sizeof title, "ukiyane roof particles of %.200s", scene_file);
        snprintf(path, sizeof path, "%s/roof.vtk", dir);
        UK_CALL_GOTO(uk_vtk_write_particles(path, roof, NULL, NULL, 0, NULL, title));
        (*n_written)++;
    }
cleanup:
    uk_mesh_destroy(&mesh);
    uk_roof_destroy(&roof);
    free(scene_file);
    return status;
}
