/* Output files written atomically: a temporary file beside the target (made with mkstemp in the
 * same directory, so the final rename stays within one file system), renamed over the target
 * only once it is complete and on disk. */
#define _POSIX_C_SOURCE 200809L

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <freeboard/output.h>

/* Suffix of the temporary file; the X's are replaced by mkstemp. */
static const char TMP_SUFFIX[] = ".tmp.XXXXXX";

/* Mode of a new output file: what a plain fopen would give under the usual umask 022. */
#define FB_NEW_FILE_MODE 0644

/* Writes "cannot write 'path': strerror(err)" into msg (which may be NULL). */
static void io_message(char* msg, size_t msg_size, const char* path, int err) {
    if (msg != NULL && msg_size > 0) {
        snprintf(msg, msg_size, "cannot write '%s': %s", path, strerror(err));
    }
}

/* Frees the names and clears the handle, so that a second abort or commit does nothing. */
static void release(fbAtomicFile* file) {
    free(file->path);
    free(file->tmp);
    file->stream = NULL;
    file->path = NULL;
    file->tmp = NULL;
}

/* Best effort: makes a completed rename durable by syncing the directory that holds `path`. */
static void sync_directory(const char* path) {
    const char* slash = strrchr(path, '/');
    char* dir;
    if (slash == NULL) {
        dir = malloc(2);
        if (dir != NULL) {
            strcpy(dir, ".");
        }
    } else {
        size_t len = (size_t)(slash - path);
        if (len == 0) {
            len = 1; /* the root directory */
        }
        dir = malloc(len + 1);
        if (dir != NULL) {
            memcpy(dir, path, len);
            dir[len] = '\0';
        }
    }
    if (dir == NULL) {
        return;
    }
    int fd = open(dir, O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        (void)fsync(fd);
        (void)close(fd);
    }
    free(dir);
}

fbStatus fb_atomic_open(fbAtomicFile* file, const char* path, char* msg, size_t msg_size) {
    assert(file != NULL && path != NULL);
    file->stream = NULL;
    file->path = NULL;
    file->tmp = NULL;

    /* Copy the final name and build the template "<path>.tmp.XXXXXX". */
    size_t len = strlen(path);
    file->path = malloc(len + 1);
    file->tmp = malloc(len + sizeof TMP_SUFFIX);
    if (file->path == NULL || file->tmp == NULL) {
        release(file);
        io_message(msg, msg_size, path, ENOMEM);
        return FB_ERR_NOMEM;
    }
    memcpy(file->path, path, len + 1);
    memcpy(file->tmp, path, len);
    memcpy(file->tmp + len, TMP_SUFFIX, sizeof TMP_SUFFIX);

    /* Create the temporary file beside the target. */
    int fd = mkstemp(file->tmp);
    if (fd < 0) {
        int err = errno;
        release(file);
        io_message(msg, msg_size, path, err);
        return FB_ERR_IO;
    }

    /* mkstemp makes it private (0600): give it the target's mode if the target exists, else a
     * plain file's. Not fatal if it fails. */
    struct stat st;
    mode_t mode = FB_NEW_FILE_MODE;
    if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
        mode = st.st_mode & 07777;
    }
    (void)fchmod(fd, mode);

    /* Wrap it in a stream for the caller. */
    file->stream = fdopen(fd, "wb");
    if (file->stream == NULL) {
        int err = errno;
        (void)close(fd);
        (void)unlink(file->tmp);
        release(file);
        io_message(msg, msg_size, path, err);
        return FB_ERR_IO;
    }
    return FB_OK;
}

fbStatus fb_atomic_commit(fbAtomicFile* file, char* msg, size_t msg_size) {
    assert(file != NULL);
    if (file->stream == NULL) {
        io_message(msg, msg_size, file->path != NULL ? file->path : "(closed file)", EBADF);
        release(file);
        return FB_ERR_IO;
    }

    /* Flush the stream and the file to disk; a write error seen earlier counts as well. */
    int err = 0;
    errno = 0;
    if (fflush(file->stream) != 0) {
        err = errno != 0 ? errno : EIO;
    } else if (ferror(file->stream)) {
        err = EIO;
    } else if (fsync(fileno(file->stream)) != 0) {
        err = errno;
    }

    /* Close it: a close error also means the data may not be there. */
    if (fclose(file->stream) != 0 && err == 0) {
        err = errno != 0 ? errno : EIO;
    }
    file->stream = NULL;

    /* Rename over the target, or remove the temporary file on any failure. */
    if (err == 0 && rename(file->tmp, file->path) != 0) {
        err = errno;
    }
    if (err != 0) {
        (void)unlink(file->tmp);
        io_message(msg, msg_size, file->path, err);
        release(file);
        return FB_ERR_IO;
    }
    sync_directory(file->path);
    release(file);
    return FB_OK;
}

void fb_atomic_abort(fbAtomicFile* file) {
    assert(file != NULL);

    /* Close and remove the temporary file, if this handle still has one. */
    if (file->stream != NULL) {
        (void)fclose(file->stream);
    }
    if (file->tmp != NULL) {
        (void)unlink(file->tmp);
    }
    release(file);
}
