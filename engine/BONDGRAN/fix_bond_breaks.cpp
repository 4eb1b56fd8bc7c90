/* ----------------------------------------------------------------------
   failcast BONDGRAN package for LIGGGHTS-PUBLIC 3.8.0
   Copyright (C) the failcast authors. GNU General Public License v2 or later.
------------------------------------------------------------------------- */

#include <string.h>
#include <algorithm>
#include <vector>
#include "fix_bond_breaks.h"
#include "bond_gran_brittle.h"
#include "bond_gran_history.h"
#include "comm.h"
#include "error.h"
#include "force.h"

using namespace LAMMPS_NS;
using namespace FixConst;
using namespace BondGran;

static const char COLUMNS[] =
  "step time tag_a tag_b x y z mode energy radius_a radius_b tension shear bending twisting";

FixBondBreaks::FixBondBreaks(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg), file(NULL), bond(NULL)
{
  if (narg != 4) error->all(FLERR,"Illegal fix bond/breaks command: expected one file name");
  if (comm->me == 0) {
    file = fopen(arg[3],"w");
    if (file == NULL) {
      char msg[512];
      snprintf(msg,sizeof(msg),"Fix bond/breaks cannot open its file %s",arg[3]);
      error->one(FLERR,msg);
    }
    fprintf(file,"# bond breaks (fix bond/breaks), the deck's units; mode: 1 tension, "
            "2 shear, 3 bending, 4 twisting\n%s\n",COLUMNS);
    fflush(file);
  }
}

FixBondBreaks::~FixBondBreaks()
{
  if (file) fclose(file);
}

int FixBondBreaks::setmask()
{
  return POST_RUN;
}

void FixBondBreaks::init()
{
  bond = dynamic_cast<BondGranBrittle *>(force->bond_match("gran/brittle"));
  if (bond == NULL) error->all(FLERR,"Fix bond/breaks requires bond_style gran/brittle");
  bond->log_breaks();
}

/* ----------------------------------------------------------------------
   every processor's breaks of this run to processor 0, which writes them
   in an order that does not depend on how the sample is split
------------------------------------------------------------------------- */

void FixBondBreaks::post_run()
{
  std::vector<double> mine;
  bond->take_breaks(mine);
  const int nprocs = comm->nprocs;
  int count = (int) mine.size();
  std::vector<int> counts(nprocs,0), offsets(nprocs,0);
  MPI_Gather(&count,1,MPI_INT,&counts[0],1,MPI_INT,0,world);
  int total = 0;
  for (int p = 0; p < nprocs; p++) {
    offsets[p] = total;
    total += counts[p];
  }
  std::vector<double> all(comm->me == 0 ? std::max(total,1) : 1);
  MPI_Gatherv(mine.empty() ? NULL : &mine[0],count,MPI_DOUBLE,&all[0],&counts[0],&offsets[0],
              MPI_DOUBLE,0,world);
  if (comm->me != 0 || total == 0) return;

  const int breaks = total/BREAK_RECORD_VALUES;
  const BreakRecord *records = reinterpret_cast<const BreakRecord *>(&all[0]);
  std::vector<const BreakRecord *> order(breaks);
  for (int k = 0; k < breaks; k++) order[k] = &records[k];
  std::sort(order.begin(),order.end(),[](const BreakRecord *p, const BreakRecord *q) {
    if (p->step != q->step) return p->step < q->step;
    if (p->tag_a != q->tag_a) return p->tag_a < q->tag_a;
    return p->tag_b < q->tag_b;
  });
  for (int k = 0; k < breaks; k++) {
    const BreakRecord &r = *order[k];
    fprintf(file,"%.0f %.17g %.0f %.0f %.17g %.17g %.17g %.0f %.17g %.17g %.17g %.17g %.17g "
            "%.17g %.17g\n",r.step,r.time,r.tag_a,r.tag_b,r.midpoint[0],r.midpoint[1],
            r.midpoint[2],r.mode,r.energy,r.radius_a,r.radius_b,r.tension,r.shear,r.bending,
            r.twisting);
  }
  fflush(file);
}
