import csv,sys
import matplotlib
matplotlib.use('Agg')
import matplotlib.pyplot as plt
rows=list(csv.DictReader(open(sys.argv[1])))
fig,ax=plt.subplots(1,2,figsize=(9,3.6))
for lay in ('wall-symmetry','wall-wall'):
  r=[x for x in rows if x['layout']==lay]
  n=[int(x['ny']) for x in r]; e=[float(x['l2_error_rel']) for x in r]; t=[float(x['wall_time_s']) for x in r]
  ax[0].loglog(n,e,'o-',label=lay); ax[1].loglog(t,e,'o-',label=lay)
n=[12,96]; ax[0].loglog(n,[2e-3*(12/k)**2 for k in n],'k--',label='slope -2')
ax[0].set_xlabel('cells across the channel'); ax[0].set_ylabel('L2 error / U bulk')
ax[1].set_xlabel('wall time of the steady solve (s)'); ax[1].set_ylabel('L2 error / U bulk')
for a in ax: a.grid(True,which='both',alpha=0.3); a.legend()
fig.tight_layout(); fig.savefig(sys.argv[2],dpi=120)
