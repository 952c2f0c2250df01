/*
 * fake_comedi.h - the libcomedi calls the comedi tests replace at link
 * time (their .ldflags pass --wrap=NAME for each): test_comedi.c scripts
 * reads call by call, test_comedi_daemon.c streams from a forked tankd.
 * Each test defines every __wrap_ function listed here; the prototypes
 * live once so the two fakes cannot drift from the library's signatures.
 */
#ifndef TOWTANK_TESTS_FAKE_COMEDI_H
#define TOWTANK_TESTS_FAKE_COMEDI_H

#include <sys/types.h>
#include <comedilib.h>

ssize_t __real_read(int fd, void *buf, size_t n);
ssize_t __wrap_read(int fd, void *buf, size_t n);
comedi_t *__wrap_comedi_open(const char *fn);
int __wrap_comedi_close(comedi_t *it);
int __wrap_comedi_get_subdevice_type(comedi_t *it, unsigned int s);
int __wrap_comedi_get_subdevice_flags(comedi_t *it, unsigned int s);
lsampl_t __wrap_comedi_get_maxdata(comedi_t *it, unsigned int s, unsigned int ch);
comedi_range *__wrap_comedi_get_range(comedi_t *it, unsigned int s, unsigned int ch,
    unsigned int r);
int __wrap_comedi_get_cmd_generic_timed(comedi_t *it, unsigned int s, comedi_cmd *cmd,
    unsigned int nch, unsigned int ns);
int __wrap_comedi_command_test(comedi_t *it, comedi_cmd *cmd);
int __wrap_comedi_command(comedi_t *it, comedi_cmd *cmd);
int __wrap_comedi_cancel(comedi_t *it, unsigned int s);
int __wrap_comedi_fileno(comedi_t *it);
int __wrap_comedi_set_buffer_size(comedi_t *it, unsigned int s, unsigned int size);
char *__wrap_comedi_get_default_calibration_path(comedi_t *it);
int __wrap_comedi_errno(void);
const char *__wrap_comedi_strerror(int e);

#endif
