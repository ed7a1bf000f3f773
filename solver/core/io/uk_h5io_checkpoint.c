/* uk_h5io_checkpoint — the checkpoint of a results file being written:
 * /checkpoint/state, uint8 [2, S], two slots of S bytes each (the run's raw
 * state, docs/formats.md).  Created with the file, before SWMR writing
 * starts (its size is fixed then), allocated and zero-filled at creation, so
 * that writing a slot later is an overwrite in place that adds no metadata. */
#include "uk_h5io_impl.h"

#include <stdlib.h>

#include "uk_error.h"

int uk_h5_checkpoint_create(hid_t file, size_t slot_bytes, const char *path, hid_t *out)
{
    int status = UK_OK;
    hid_t g = -1, space = -1, dcpl = -1;
    hsize_t dims[2] = {2, slot_bytes};
    *out = -1;
    H5_CHECK_GOTO((g = uk_h5_group_create(file, "checkpoint")) >= 0, UK_ERR_IO, "%s: cannot create group /checkpoint",
                  path);
    H5_CHECK_GOTO((space = H5Screate_simple(2, dims, NULL)) >= 0, UK_ERR_LIB, "%s: cannot make a dataspace", path);
    H5_CHECK_GOTO((dcpl = uk_h5_dcpl()) >= 0 && H5Pset_layout(dcpl, H5D_CONTIGUOUS) >= 0 &&
                      H5Pset_alloc_time(dcpl, H5D_ALLOC_TIME_EARLY) >= 0 &&
                      H5Pset_fill_time(dcpl, H5D_FILL_TIME_ALLOC) >= 0,
                  UK_ERR_LIB, "%s: cannot set the layout of /checkpoint/state", path);
    H5_CHECK_GOTO((*out = H5Dcreate2(g, "state", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT)) >= 0,
                  UK_ERR_IO, "%s: cannot create /checkpoint/state", path);
    UK_CALL_GOTO(uk_h5_attr_write_string(*out, "description",
                                         "the run's state at its last two checkpoints, for --resume", path));
cleanup:
    uk_h5_close(dcpl);
    uk_h5_close(space);
    uk_h5_close(g);
    return status;
}

int uk_h5_checkpoint_write(hid_t ds, size_t slot_bytes, int slot, const void *data, const char *path)
{
    int status = UK_OK;
    hid_t fspace = -1, mspace = -1;
    hsize_t start[2] = {(hsize_t)slot, 0}, count[2] = {1, slot_bytes}, n = slot_bytes;
    H5_CHECK_GOTO((fspace = H5Dget_space(ds)) >= 0 &&
                      H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) >= 0 &&
                      (mspace = H5Screate_simple(1, &n, NULL)) >= 0,
                  UK_ERR_LIB, "%s: cannot select checkpoint slot %d", path, slot);
    H5_CHECK_GOTO(H5Dwrite(ds, H5T_NATIVE_UCHAR, mspace, fspace, H5P_DEFAULT, data) >= 0, UK_ERR_IO,
                  "%s: cannot write checkpoint slot %d", path, slot);
cleanup:
    uk_h5_close(mspace);
    uk_h5_close(fspace);
    return status;
}

int uk_h5io_checkpoint_read(const char *path, size_t *slot_bytes, unsigned char **slots)
{
    int status = UK_OK;
    hid_t file = -1, g = -1, ds = -1;
    uk_h5_quiet();
    *slots = NULL;
    *slot_bytes = 0;
    UK_CALL_GOTO(uk_h5_open_read(path, "results file", &file));
    UK_CALL_GOTO(uk_h5_check_format(file, path, "results file", UK_H5_RESULTS_FORMAT, NULL));
    htri_t ex = H5Lexists(file, "checkpoint", H5P_DEFAULT);
    if (ex > 0) ex = H5Lexists(file, "checkpoint/state", H5P_DEFAULT);
    UK_CHECK_GOTO(ex > 0, UK_ERR_INPUT, "%s: has no checkpoint (/checkpoint/state): it cannot be resumed", path);
    hsize_t want[2] = {2, 0}, got[2];
    H5_CHECK_GOTO((g = H5Gopen2(file, "checkpoint", H5P_DEFAULT)) >= 0, UK_ERR_INPUT, "%s: cannot open /checkpoint",
                  path);
    UK_CALL_GOTO(uk_h5_dataset_open_checked(g, "state", "/checkpoint", H5T_INTEGER, 2, want, got, path, &ds));
    UK_CHECK_GOTO(got[1] > 0 && (*slots = malloc(2 * (size_t)got[1])) != NULL, UK_ERR_NOMEM, "out of memory");
    UK_CALL_GOTO(uk_h5_dataset_read_all(ds, H5T_NATIVE_UCHAR, *slots, 2 * got[1], "/checkpoint/state", path));
    *slot_bytes = (size_t)got[1];
cleanup:
    uk_h5_close(ds);
    uk_h5_close(g);
    if (file >= 0) {
        H5Fclose(file); /* read-only */
        H5Eclear2(H5E_DEFAULT);
    }
    if (status != UK_OK) {
        free(*slots);
        *slots = NULL;
    }
    return status;
}
